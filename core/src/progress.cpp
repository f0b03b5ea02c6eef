#include "tviv/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace tviv {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, std::uint64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled && stderr_is_terminal()) {}

Progress::~Progress() {
  if (!enabled_) return;
  draw(total_);
  std::fputc('\n', stderr);
}

void Progress::advance(std::uint64_t n) {
  const std::uint64_t done = done_.fetch_add(n, std::memory_order_relaxed) + n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock || now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done);
}

void Progress::draw(std::uint64_t done) {
  const double fraction = total_ ? double(std::min(done, total_)) / double(total_) : 1.0;
  const int width = 30, filled = static_cast<int>(fraction * width);
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled,
               "==============================", width - filled, "", int(fraction * 100));
  std::fflush(stderr);
}

}  // namespace tviv
