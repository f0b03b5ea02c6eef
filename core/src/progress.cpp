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
  const std::uint64_t shown = std::min(done, total_);
  const double fraction = total_ ? double(shown) / double(total_) : 1.0;
  const int width = 30, filled = static_cast<int>(fraction * width);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // The estimate assumes the remaining items cost what the done ones did on average.
  char left[48] = "";
  if (shown > 0 && shown < total_)
    std::snprintf(left, sizeof left, ", about %.0f s left", elapsed / double(shown) * double(total_ - shown));
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %llu/%llu, %.1f s%s   ", label_.c_str(), filled,
               "==============================", width - filled, "", int(fraction * 100),
               static_cast<unsigned long long>(shown), static_cast<unsigned long long>(total_),
               elapsed, left);
  std::fflush(stderr);
}

}  // namespace tviv
