#pragma once
// Synthetic inputs for testing and demonstrating the renderer before (and independently of) the
// geometry stage: 4D regions made of 4-simplices, and a small projection along t written for
// test data only (exact on the dyadic coordinates used here; the product's projection with exact
// predicates lives in geometry/).
#include <cstdint>
#include <functional>

#include "tviv/core/meshes.hpp"

namespace tviv::render::synthetic {

// Projects every 4-simplex along t and decomposes it as the cone from its Radon point R over the
// boundary triangles of the projected hull that do not contain R (the paper's Table 2). R gets
// dt(R) = |sum lambda_i t_i| / Lambda and t(R) = (t+ + t-) / 2; hull vertices get dt = 0. Decisions
// are exact when the coordinates are dyadic rationals with few bits (as produced below).
ThickTetMesh project_along_t(const SimplexMesh4& simplices);

// Kuhn tetrahedra (6 per cube) of the cubes (i, j, k) of an nx x ny x nz grid with unit spacing
// and origin `origin`, for which keep(i, j, k) is true (all when keep is empty).
TetMesh3 grid_tets(int nx, int ny, int nz, std::array<double, 3> origin = {0, 0, 0},
                   const std::function<bool(int, int, int)>& keep = {});

// The 4D region swept by the unit cubes (i, j, k) of an nx x ny x nz grid (origin `origin`,
// those with keep(i, j, k) true, all when keep is empty) moving by (t - t0) * velocity over
// [t0, t1], as 4-simplices: each cube x [t0, t1] (a parallelotope) is coned from a fixed generic
// interior point over its 8 boundary 3-cubes, each cut into 6 Kuhn tetrahedra (48 simplices per
// cell). The simplices are in general position and their projections along t overlap unevenly
// (the paper's Figure 4 pattern under plain PT). Velocity 0 gives the paper's constant plate.
SimplexMesh4 swept_cubes(int nx, int ny, int nz, std::array<double, 3> velocity, double t0,
                         double t1, std::array<double, 3> origin = {0, 0, 0},
                         const std::function<bool(int, int, int)>& keep = {});

// n random tetrahedra in [0, 1]^3 (edge length about `size`), random t in [t0, t1] and dt in
// [0, 1] at each vertex. Deterministic for a seed.
ThickTetMesh random_thick_tets(std::size_t n, std::uint64_t seed, double size = 0.3,
                               double t0 = 0.0, double t1 = 1.0);

// The surface triangles of a tetrahedral mesh (faces used by one tetrahedron).
TriMesh3 boundary_triangles(const TetMesh3& mesh);

}  // namespace tviv::render::synthetic
