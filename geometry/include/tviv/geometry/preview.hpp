#pragma once
// A whole-run preview, APPROXIMATE by construction: what additive compositing of the exact
// projection along t shows, computed without extracting anything.
//
// Along t, the exact image integrates, along each ray, the fibre length at each point p: the
// time the field's space-time interpolant at p spends in [alpha, beta] (DESIGN.md section 3),
// coloured by the times of that stay. The preview keeps only the grid nodes' own histories:
// per node, in one pass over the steps, the time its piecewise-linear history f(node, t)
// spends in [alpha, beta] (duration) and the mean time of that stay (first moment / duration).
// It then draws the grid's cells as tetrahedra whose vertices carry dt = duration and t = mean
// time: an emission volume the projected-tetrahedra renderer draws in one frame. The error is
// the difference between the fibre length inside a cell and the linear interpolation of its
// nodes' durations over the cell's tetrahedra: zero where the duration is linear over each
// tetrahedron (tests/geometry/preview_test.cpp), otherwise reported against the exact image
// (notebook 03). Cost: one scan of the values per step, no table, no simplices.
#include <cstdint>
#include <limits>
#include <vector>

#include "tviv/core/meshes.hpp"
#include "tviv/core/time_series.hpp"

namespace tviv {

struct TimeInInterval {
  std::vector<double> duration;   // per node: measure of {t : alpha <= f(node, t) <= beta}
  std::vector<double> mean_time;  // per node: mean t over that set (the stay's midpoint if
                                  // duration is 0: the step's time where f first enters)
  double first_time = 0, last_time = 0;
};

// The closed form per linear segment f(t0) = f0, f(t1) = f1 of a node's history: the length of
// {t in [t0, t1] : alpha <= f(t) <= beta} and the integral of t over it.
struct SegmentStay {
  double duration = 0, moment = 0;
};
SegmentStay segment_stay(double f0, double f1, double t0, double t1, double alpha, double beta);

// Steps first..last (inclusive; max = to the end) of `series`. Throws InputError for NaN or
// alpha > beta and for fewer than two steps.
TimeInInterval time_in_interval(const TimeSeries& series, double alpha, double beta,
                                std::size_t first_step = 0,
                                std::size_t last_step = std::numeric_limits<std::size_t>::max());

// The emission volume: hexahedral cells split into the 6 Kuhn tetrahedra along their 0-7
// diagonal (conforming between neighbours), tetrahedral cells as they are; positions relative to
// position_origin(grid) (mesh.origin); every tetrahedron positively oriented (exact orient3d),
// flat ones dropped; dt = duration, t = mean time per vertex; tet_class 0 and tet_source the cell.
ThickTetMesh preview_volume(const Grid& grid, const TimeInInterval& stay);

}  // namespace tviv
