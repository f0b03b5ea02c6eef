#pragma once
// The box of an interval volume computed from the node values alone, without extracting it: what
// a renderer needs to frame a camera on the volume before the volume is streamed pair by pair.
//
// Per space-time cell the convex-hull method's polytope is the hull of the cell's nodes inside
// the interval (digit 1, table_entry.hpp) and of the alpha and beta crossings on the cell's
// edges whose end digits differ (spatial edges at each step, time edges between steps), so the
// volume's vertex set is the union of those points and its box is their box; projected along a
// direction (a linear map) the box of the projected points is the box of the projected volume.
// The crossings are computed as extraction computes them (edge_parameter from the edge's lower
// space-time node), so the box agrees with the box of the extracted and projected points to the
// rounding of adding the mesh origin (tests/geometry/volume_bounds_test.cpp).
//
// Cost: one scan of the values per step (steps are loaded once each), no table, no simplices.
#include <array>
#include <limits>

#include "tviv/core/time_series.hpp"
#include "tviv/geometry/project.hpp"

namespace tviv {

struct VolumeBox {
  std::array<double, 3> lo{std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
  std::array<double, 3> hi{-std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  bool empty() const { return !(lo[0] <= hi[0]); }
  void add(const std::array<double, 3>& p);
};

// The world-coordinate box of the interval volume of steps first..last (inclusive; max = to the
// end) of `series` over [alpha, beta], projected with `frame` (the box the projected
// tetrahedra's world_points span). Empty when the interval meets no cell.
VolumeBox interval_volume_box(const TimeSeries& series, double alpha, double beta,
                              const ProjectionFrame& frame, std::size_t first_step = 0,
                              std::size_t last_step = std::numeric_limits<std::size_t>::max());

}  // namespace tviv
