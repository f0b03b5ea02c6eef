#pragma once
// The stage report of a scene run. A streamed run interleaves its stages (each step pair is
// extracted, projected and drawn before the next), so a stage's time is summed over the pairs;
// stages are listed in the order they first ran.
#include <chrono>
#include <string>
#include <vector>

namespace tviv::cli {

struct StageTime {
  std::string name;
  double seconds = 0;
  std::string detail;
};

class StageLog {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StageLog(std::vector<StageTime>& stages) : stages_(stages) {}

  // Adds `seconds` to stage `name` (listing it if new).
  void add(const std::string& name, double seconds) { find(name).seconds += seconds; }
  void detail(const std::string& name, std::string text) { find(name).detail = std::move(text); }

  // Times a block: add(name, elapsed) when done() is called.
  class Timer {
   public:
    Timer(StageLog& log, std::string name) : log_(log), name_(std::move(name)), t0_(Clock::now()) {}
    void done(std::string detail = {}) {
      log_.add(name_, std::chrono::duration<double>(Clock::now() - t0_).count());
      if (!detail.empty()) log_.detail(name_, std::move(detail));
    }

   private:
    StageLog& log_;
    std::string name_;
    Clock::time_point t0_;
  };
  Timer time(std::string name) { return Timer(*this, std::move(name)); }

 private:
  StageTime& find(const std::string& name) {
    for (StageTime& s : stages_)
      if (s.name == name) return s;
    stages_.push_back({name, 0.0, {}});
    return stages_.back();
  }
  std::vector<StageTime>& stages_;
};

}  // namespace tviv::cli
