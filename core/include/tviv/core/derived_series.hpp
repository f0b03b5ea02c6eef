#pragma once
// Time series derived from a single steady field, for data sets that have no time axis (the
// PLOT3D combustor is one steady solution). Each derivation is a known transformation, so the
// interval volume of the derived series is known in terms of the steady field's.
#include <string>
#include <vector>

#include "tviv/core/time_series.hpp"

namespace tviv {

// Step k (k = 0..steps-1, time t_k = k * time_step) carries f_k(x) = f(x) * (1 + scale * t_k).
// For scale > 0 and f > 0, alpha <= f_k <= beta  <=>  alpha / s_k <= f <= beta / s_k with
// s_k = 1 + scale * t_k: the interval volume of step k is the steady field's interval volume of
// the scaled interval. Every step is computed from the first on load.
TimeSeries scaled_in_time(const TimeSeries& steady, int steps, double scale,
                          double time_step = 1.0);

// Two (or more) variables of one data set as consecutive time steps 0, 1, ... (the issue's
// "two of its solution variables"), each taken from the same steady series' file by name.
TimeSeries variables_as_steps(const std::string& spec, const std::vector<std::string>& arrays);

// A regular-grid series sampled at the nodes of a TetGen mesh of `shape` ("box" or "sphere", see
// synthetic.hpp) scaled to fill the grid's bounding box (the sphere inscribed in it), with at most
// `max_volume` per tetrahedron in the unit shape's scale. Values are trilinear interpolation of
// each step, computed on load. This is the "TetGen-meshed shape carrying real values".
TimeSeries sample_on_tetgen_mesh(const TimeSeries& regular, const std::string& shape,
                                 double max_volume);

// Trilinear interpolation of `values` on `grid` at `p` (clamped to the grid's box).
double sample_trilinear(const RegularGrid& grid, const std::vector<double>& values, const Vec3& p);

}  // namespace tviv
