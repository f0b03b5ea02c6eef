// The cells of a series whose values lie inside the interval at both steps.
#include "tviv/core/grid.hpp"
#include "tviv/geometry/table_entry.hpp"
#include "tviv/validate/thickness.hpp"

namespace tviv {

void append_fully_inside_cells(const Grid& grid, std::span<const double> v0,
                               std::span<const double> v1, std::size_t step, double thickness,
                               double alpha, double beta, std::vector<ConstantCell>& out) {
  const std::int64_t cells = cell_count(grid);
  const int nv = cell_vertex_count(cell_kind(grid));
  std::vector<std::int64_t> nodes(static_cast<std::size_t>(nv));
  for (std::int64_t c = 0; c < cells; ++c) {
    cell_nodes(grid, c, nodes);
    bool inside = true;
    for (auto n : nodes)
      inside = inside && interval_digit(v0[static_cast<std::size_t>(n)], alpha, beta) == 1 &&
               interval_digit(v1[static_cast<std::size_t>(n)], alpha, beta) == 1;
    if (inside)
      out.push_back({static_cast<std::uint64_t>(c) + step * static_cast<std::uint64_t>(cells),
                     thickness});
  }
}

std::vector<ConstantCell> fully_inside_cells(const TimeSeries& series, double alpha, double beta) {
  std::vector<ConstantCell> out;
  if (series.step_count() < 2) return out;
  std::vector<double> v0 = series.values(0);
  for (std::size_t k = 0; k + 1 < series.step_count(); ++k) {
    std::vector<double> v1 = series.values(k + 1);
    append_fully_inside_cells(series.grid(), v0, v1, k, series.time(k + 1) - series.time(k), alpha,
                              beta, out);
    v0 = std::move(v1);
  }
  return out;
}

}  // namespace tviv
