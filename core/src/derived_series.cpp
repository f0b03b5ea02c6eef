#include "tviv/core/derived_series.hpp"

#include <cmath>
#include <memory>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"

namespace tviv {

TimeSeries scaled_in_time(const TimeSeries& steady, int steps, double scale, double time_step) {
  if (steady.step_count() != 1)
    throw InputError(steady.step_count() ? steady.step(0).source : "", "time transformation",
                     "needs a single-step series, got " + std::to_string(steady.step_count()) +
                         " steps");
  if (steps < 1 || !std::isfinite(scale) || !(time_step > 0))
    throw InputError(steady.step(0).source, "time transformation",
                     "needs steps >= 1, a finite scale and a positive time step");
  const TimeStep base = steady.step(0);
  std::vector<TimeStep> out;
  for (int k = 0; k < steps; ++k) {
    const double t = time_step * k;
    const double s = 1.0 + scale * t;
    out.push_back(TimeStep{t, base.source + " x (1 + " + std::to_string(scale) + " t) at t = " +
                                  std::to_string(t),
                           [load = base.load, s] {
                             std::vector<double> v = load();
                             for (double& x : v) x *= s;
                             return v;
                           }});
  }
  return TimeSeries(steady.grid_ptr(), std::move(out), steady.array_name());
}

TimeSeries variables_as_steps(const std::string& spec, const std::vector<std::string>& arrays) {
  if (arrays.size() < 2)
    throw InputError(spec, "variables as steps", "needs at least two array names");
  const auto data = std::make_shared<const Dataset>(read_dataset(spec));
  auto grid = std::make_shared<const Grid>(data->grid);
  std::vector<TimeStep> steps;
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    select_scalar(*data, arrays[k], spec);  // fail now, naming the array, if it is missing
    steps.push_back(TimeStep{double(k), spec + " array '" + arrays[k] + "'",
                             [data, spec, name = arrays[k]] { return select_scalar(*data, name, spec); }});
  }
  return TimeSeries(grid, std::move(steps), arrays.front());
}

}  // namespace tviv
