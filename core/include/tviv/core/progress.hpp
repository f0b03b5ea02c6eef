#pragma once
// A progress bar on standard error, drawn only when it is a terminal and not --quiet: done/total,
// elapsed seconds and an estimate of the time left. Streamed commands advance it once per step
// pair. Not drawn to files or pipes, so logs and scripts see only results, warnings and errors.
// Thread-safe: workers call advance() concurrently.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace tviv {

class Progress {
 public:
  Progress(std::string label, std::uint64_t total, bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void advance(std::uint64_t n = 1);
  bool enabled() const { return enabled_; }

 private:
  void draw(std::uint64_t done);
  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  std::atomic<std::uint64_t> done_{0};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// True when standard error is a terminal (progress bars are drawn only then).
bool stderr_is_terminal();

}  // namespace tviv
