#include "tviv/core/derived_series.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "tviv/core/error.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"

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

double sample_trilinear(const RegularGrid& grid, const std::vector<double>& values, const Vec3& p) {
  std::int64_t base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    const double u = std::clamp((p[a] - grid.origin[a]) / grid.spacing[a], 0.0,
                                double(grid.dims[a] - 1));
    base[a] = std::min<std::int64_t>(static_cast<std::int64_t>(u), std::max<std::int64_t>(0, grid.dims[a] - 2));
    frac[a] = grid.dims[a] > 1 ? u - double(base[a]) : 0.0;
  }
  double f = 0;
  for (int v = 0; v < 8; ++v) {
    double w = 1;
    std::int64_t idx[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (v >> a) & 1;
      idx[a] = std::min(base[a] + bit, grid.dims[a] - 1);
      w *= bit ? frac[a] : 1.0 - frac[a];
    }
    if (w != 0) f += w * values[structured_node(grid.dims, idx[0], idx[1], idx[2])];
  }
  return f;
}

TimeSeries sample_on_tetgen_mesh(const TimeSeries& regular, const std::string& shape,
                                 double max_volume) {
  const auto* grid = std::get_if<RegularGrid>(&regular.grid());
  const std::string source = regular.step_count() ? regular.step(0).source : "";
  if (!grid) throw InputError(source, "resampling", "needs a regular grid to sample from");
  TetrahedralGrid mesh = tetgen_mesh(shape, max_volume);
  const auto b = grid_bounds(regular.grid());
  for (Vec3& q : mesh.points)
    for (int a = 0; a < 3; ++a) {
      const double unit = shape == "sphere" ? 0.5 * (q[a] + 1.0) : q[a];  // to [0, 1]
      q[a] = b[0][a] + unit * (b[1][a] - b[0][a]);
    }
  // Scaling by positive factors keeps every tetrahedron positively oriented.
  auto shared_mesh = std::make_shared<const Grid>(std::move(mesh));
  const RegularGrid g = *grid;
  std::vector<TimeStep> steps;
  for (std::size_t k = 0; k < regular.step_count(); ++k) {
    const TimeStep& s = regular.step(k);
    steps.push_back(TimeStep{s.time, s.source + " sampled on a TetGen " + shape,
                             [g, load = s.load, shared_mesh] {
                               const std::vector<double> values = load();
                               const auto& m = std::get<TetrahedralGrid>(*shared_mesh);
                               std::vector<double> out(m.points.size());
                               for (std::size_t i = 0; i < out.size(); ++i)
                                 out[i] = sample_trilinear(g, values, m.points[i]);
                               return out;
                             }});
  }
  return TimeSeries(shared_mesh, std::move(steps), regular.array_name());
}

}  // namespace tviv
