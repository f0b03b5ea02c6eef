// Interrupting a write (SIGINT, a file-size limit) leaves no partial file and no temporary.
// The first tests fork a child that interrupts itself at a known point of write_file_atomically,
// so they are deterministic; the last one sends SIGINT to a long `tviv synth` from outside.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/interrupt_cleanup.hpp"
#include "tviv/core/io.hpp"

extern char** environ;

namespace tviv {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

bool is_temporary(const std::string& name) {
  return !name.empty() && name[0] == '.' && name.find(".tmp") != std::string::npos;
}

// Runs `body` in a forked child and returns its wait status.
template <class Body>
int in_child(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Writes half a megabyte, flushes it (so the temporary exists on disk with content), then
// interrupts itself, then would write more.
void write_then_interrupt(const fs::path& file) {
  write_file_atomically(file, [](std::ostream& os) {
    os << std::string(1 <<19, 'x');
    os.flush();
    ::raise(SIGINT);
    os << "never reached when SIGINT has its default action";
  });
}

TEST(Interrupt, WithoutCleanupTheTemporaryIsLeftBehind) {
  // The hazard the cleanup exists for (and proof that the checks below can see it).
  test::TempDir dir;
  const int status = in_child([&] { write_then_interrupt(dir / "out.vti"); });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  const auto names = entries(dir.path());
  ASSERT_EQ(names.size(), 1u);
  EXPECT_TRUE(is_temporary(names[0])) << names[0];
}

TEST(Interrupt, SigintMidWriteRemovesTheTemporaryAndStillDiesBySigint) {
  test::TempDir dir;
  test::write_text(dir / "old.vti", "previous content");
  const int status = in_child([&] {
    install_interrupt_cleanup();
    write_then_interrupt(dir / "out.vti");
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"old.vti"});
  EXPECT_EQ(test::read_text(dir / "old.vti"), "previous content");
}

TEST(Interrupt, SigintWhileOverwritingKeepsThePreviousFile) {
  test::TempDir dir;
  test::write_text(dir / "out.vti", "previous content");
  const int status = in_child([&] {
    install_interrupt_cleanup();
    write_then_interrupt(dir / "out.vti");
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"out.vti"});
  EXPECT_EQ(test::read_text(dir / "out.vti"), "previous content");
}

TEST(Interrupt, SigtermMidWriteRemovesTheTemporary) {
  test::TempDir dir;
  const int status = in_child([&] {
    install_interrupt_cleanup();
    write_file_atomically(dir / "out.vti", [](std::ostream& os) {
      os << std::string(4096, 'x');
      os.flush();
      ::raise(SIGTERM);
    });
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Interrupt, FileSizeLimitIsAWriteFailureNotADeath) {
  // ulimit -f: without SIGXFSZ ignored the kernel kills the writer and the temporary remains.
  test::TempDir dir;
  const int status = in_child([&] {
    install_interrupt_cleanup();
    struct rlimit limit {};
    limit.rlim_cur = limit.rlim_max = 64 * 1024;
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_file_atomically(dir / "out.vti",
                            [](std::ostream& os) { os << std::string(1 << 20, 'x'); });
    } catch (const InputError& e) {
      ::_exit(std::string(e.what()).find("out.vti") != std::string::npos ? 42 : 43);
    }
    ::_exit(44);
  });
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 42) << "43: message does not name the file; 44: no error";
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Interrupt, ConcurrentWritersAreAllCleanedUp) {
  // Several threads mid-write when the signal comes: every temporary is removed.
  test::TempDir dir;
  const int status = in_child([&] {
    install_interrupt_cleanup();
    std::atomic<int> started{0};
    std::vector<std::thread> writers;
    for (int i = 0; i < 8; ++i)
      writers.emplace_back([&, i] {
        write_file_atomically(dir / ("out" + std::to_string(i) + ".vti"), [&](std::ostream& os) {
          os << "partial";
          os.flush();
          ++started;
          for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        });
      });
    while (started < 8) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ::raise(SIGINT);
    for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Interrupt, SigintDuringLongSynthLeavesOnlyCompleteFiles) {
  const char* bin = std::getenv("TVIV_BIN");
  ASSERT_NE(bin, nullptr) << "TVIV_BIN not set";
  test::TempDir dir;
  const std::string pvd = (dir / "big.pvd").string();
  // Many steps of the default size (`--dims` is not used: CLI11 currently asks it for 9 values).
  std::vector<std::string> args{bin, "synth", "blobs", "--steps", "2000", "-o", pvd, "--quiet",
                                "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(::posix_spawn(&pid, bin, nullptr, nullptr, argv.data(), environ), 0);
  // Wait until a temporary exists (so the signal lands mid-write), at most 120 s.
  bool mid_write = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!mid_write && std::chrono::steady_clock::now() < give_up) {
    for (const auto& name : entries(dir.path())) mid_write |= is_temporary(name);
    if (!mid_write) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "tviv synth ended before a write";
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(mid_write) << "no temporary seen within 120 s";
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit code " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_FALSE(fs::exists(pvd)) << "the .pvd must not list steps that were never written";
  for (const auto& name : entries(dir.path())) {
    EXPECT_FALSE(is_temporary(name)) << "temporary left behind: " << name;
    if (is_temporary(name)) continue;
    // Every file left is a complete step file.
    EXPECT_NO_THROW(read_dataset((dir / name).string())) << name;
  }
}

}  // namespace
}  // namespace tviv
