#pragma once
// Helpers shared by the tests: where the real data is, temporary folders, running the CLI.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace tviv::test {

// The real data folder (TVIV_DATA_DIR, set by CMake's TVIV_DATA_DIR), or "" when absent.
inline std::filesystem::path data_dir() {
  const char* env = std::getenv("TVIV_DATA_DIR");
  std::filesystem::path dir = env ? env : "../shared/data";
  return std::filesystem::is_directory(dir) ? dir : std::filesystem::path();
}

// Skips the current test with a clear message unless data_dir()/relative exists.
#define TVIV_REQUIRE_DATA(relative)                                                        \
  do {                                                                                    \
    if (::tviv::test::data_dir().empty() ||                                               \
        !std::filesystem::exists(::tviv::test::data_dir() / (relative)))                  \
      GTEST_SKIP() << "real data '" << (relative) << "' not found under TVIV_DATA_DIR ("  \
                   << (std::getenv("TVIV_DATA_DIR") ? std::getenv("TVIV_DATA_DIR") : "unset") \
                   << "); skipping";                                                      \
  } while (0)

inline std::filesystem::path data_file(const std::string& relative) {
  return data_dir() / relative;
}

// A fresh temporary folder, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("tviv-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs the tviv program (TVIV_BIN) with `args` (already shell-quoted as needed).
inline CommandResult run_tviv(const std::string& args) {
  const char* bin = std::getenv("TVIV_BIN");
  EXPECT_NE(bin, nullptr) << "TVIV_BIN not set";
  TempDir tmp;
  const auto out = tmp / "out.txt", err = tmp / "err.txt";
  const std::string cmd = std::string("'") + (bin ? bin : "tviv") + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

}  // namespace tviv::test
