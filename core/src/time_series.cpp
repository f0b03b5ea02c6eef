#include "tviv/core/time_series.hpp"

#include <cmath>

#include "tviv/core/dataset.hpp"
#include "tviv/core/error.hpp"

namespace tviv {

TimeSeries::TimeSeries(std::shared_ptr<const Grid> grid, std::vector<TimeStep> steps,
                       std::string array_name)
    : grid_(std::move(grid)), steps_(std::move(steps)), array_name_(std::move(array_name)) {
  std::vector<double> times;
  times.reserve(steps_.size());
  for (const TimeStep& s : steps_) times.push_back(s.time);
  check_increasing_times(times, steps_.empty() ? std::string() : steps_.front().source);
}

std::vector<double> TimeSeries::values(std::size_t k) const {
  const TimeStep& s = steps_.at(k);
  std::vector<double> v = s.load();
  const auto expected = static_cast<std::size_t>(node_count(*grid_));
  if (v.size() != expected)
    throw InputError(s.source, "array '" + array_name_ + "'",
                     "has " + std::to_string(v.size()) + " values but the grid has " +
                         std::to_string(expected) + " nodes");
  if (!allow_nonfinite_) check_finite(v, s.source, array_name_);
  return v;
}

TimeSeries TimeSeries::slice(std::size_t first, std::size_t last) const {
  if (first > last || last >= steps_.size())
    throw InputError("", "steps",
                     "step range " + std::to_string(first) + ":" + std::to_string(last) +
                         " is outside the series of " + std::to_string(steps_.size()) + " steps");
  TimeSeries part(grid_, std::vector<TimeStep>(steps_.begin() + first, steps_.begin() + last + 1),
                  array_name_);
  part.allow_nonfinite_ = allow_nonfinite_;
  part.warnings_ = warnings_;
  part.first_step_number_ = first_step_number_ + first;
  return part;
}

TimeSeries make_in_memory_series(Grid grid, std::vector<double> times,
                                 std::vector<std::vector<double>> fields, std::string name) {
  auto shared_grid = std::make_shared<const Grid>(std::move(grid));
  std::vector<TimeStep> steps;
  for (std::size_t k = 0; k < times.size(); ++k) {
    auto field = std::make_shared<const std::vector<double>>(std::move(fields.at(k)));
    steps.push_back(TimeStep{times[k], "synthetic:" + name + "[" + std::to_string(k) + "]",
                             [field] { return *field; }});
  }
  return TimeSeries(shared_grid, std::move(steps), name);
}

void check_increasing_times(const std::vector<double>& times, const std::string& source) {
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]))
      throw InputError(source, "step " + std::to_string(k + 1), "time is NaN or infinite");
    if (k > 0 && !(times[k] > times[k - 1]))
      throw InputError(source, "step " + std::to_string(k + 1),
                       "times must increase strictly, got " + std::to_string(times[k - 1]) +
                           " then " + std::to_string(times[k]));
  }
}

}  // namespace tviv
