// Ctrl-C during a streamed `tviv extract` leaves nothing in the output folder: the .tv4 sections
// are written to temporaries unlinked as soon as they are opened (extract_io.hpp), so they die
// with the process, and the .tv4 itself only appears by rename at the end. Checked to fail once
// (2026-12-12) with the unlink commented out: the five section files were left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

extern char** environ;

namespace tviv {
namespace {

namespace fs = std::filesystem;

// How many of `pid`'s open files are in `dir` (the section temporaries: "(deleted)" ones when
// unlinked as they should be; counted either way, so that a writer that forgot to unlink them
// fails the emptiness check below rather than this wait).
int open_files_in(pid_t pid, const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    const std::string target = fs::read_symlink(fd.path(), link_ec).string();
    if (!link_ec && target.rfind(dir.string() + "/", 0) == 0) ++n;
  }
  return n;
}

TEST(InterruptStream, SigintDuringStreamedExtractLeavesNothing) {
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr) << "TVIV_BIN not set";
  test::TempDir dir;
  const std::string out = (dir / "long.tv4").string();
  // 99 steps of 48^3 blobs: several seconds of streaming.
  std::vector<std::string> args{bin, "extract", "--data", "synthetic:blobs", "--synth-dims", "48",
                                "48", "48", "--synth-steps", "99", "--alpha", "20", "--beta", "40",
                                "--quiet", "--threads", "1", "-o", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, bin, nullptr, nullptr, argv.data(), environ), 0);
  // Wait until the five sections are open (streaming has begun), at most 60 s; then let a few
  // pairs be written into them.
  bool streaming = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!streaming && std::chrono::steady_clock::now() < give_up) {
    streaming = open_files_in(pid, dir.path()) >= 5;
    if (!streaming) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "tviv extract ended before streaming";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int status = 0;
  const bool still_running = ::waitpid(pid, &status, WNOHANG) == 0;
  ::kill(pid, SIGINT);
  if (still_running) ::waitpid(pid, &status, 0);
  ASSERT_TRUE(streaming) << "the section temporaries were never seen open";
  ASSERT_TRUE(still_running) << "finished within 0.3 s of streaming: the series is too short";
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit code " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a file was left in the output folder";
}

// Pieces in place below `dir` (piece_*.vtu inside a collection's temporary folder; not the
// temporary of the piece being written).
int pieces_below(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().filename().string().rfind("piece_", 0) == 0) ++n;
  return n;
}

// Ctrl-C while a command writes a .pvd collection piece by piece (the pieces go into a hidden
// temporary folder beside the .pvd, swapped in at the end) removes the pieces and their folder:
// the interrupt cleanup knows the folder and how many pieces it holds (interrupt_cleanup.hpp).
// Checked to fail (2026-12-22) with the piece count not passed to the cleanup: the hidden
// folder stayed with its pieces.
void interrupt_while_writing_pieces(const std::vector<std::string>& command) {
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr) << "TVIV_BIN not set";
  test::TempDir dir;
  std::vector<std::string> args{bin};
  for (const std::string& a : command)  // OUT.ext: the output, in the temporary folder
    args.push_back(a.rfind("OUT.", 0) == 0 ? (dir / ("long" + a.substr(3))).string() : a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, bin, nullptr, nullptr, argv.data(), environ), 0);
  // Wait until three pieces are in place (at most 60 s).
  bool writing = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!writing && std::chrono::steady_clock::now() < give_up) {
    writing = pieces_below(dir.path()) >= 3;
    int status = 0;
    if (!writing && ::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "ended before three pieces";
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  const bool still_running = ::waitpid(pid, &status, WNOHANG) == 0;
  ::kill(pid, SIGINT);
  if (still_running) ::waitpid(pid, &status, 0);
  ASSERT_TRUE(writing) << "no piece was ever written";
  ASSERT_TRUE(still_running) << "finished before the interrupt: the series is too short";
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit code " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  std::string left;
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    left += " " + fs::relative(e.path(), dir.path()).string();
  EXPECT_TRUE(fs::is_empty(dir.path())) << "left behind:" << left;
}

TEST(InterruptStream, SigintDuringStreamedProjectLeavesNoPieces) {
  interrupt_while_writing_pieces({"project", "--data", "synthetic:blobs", "--synth-dims", "32,32,32",
                                  "--synth-steps", "99", "--alpha", "20", "--beta", "40", "--quiet",
                                  "--no-validate", "--threads", "1", "-o", "OUT.pvd"});
}

TEST(InterruptStream, SigintDuringExtractBoundariesLeavesNoPieces) {
  interrupt_while_writing_pieces({"extract", "--data", "synthetic:blobs", "--synth-dims", "32,32,32",
                                  "--synth-steps", "99", "--alpha", "20", "--beta", "40", "--quiet",
                                  "--no-validate", "--boundaries", "--threads", "1", "-o", "OUT.tv4"});
}

}  // namespace
}  // namespace tviv
