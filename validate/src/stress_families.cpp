// Generators of the projection stress families (see stress.hpp).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "tviv/validate/stress.hpp"

namespace tviv {
namespace {

using P4 = std::array<double, 4>;

int permutation_parity(const std::array<int, 4>& p) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2;
}

SimplexMesh4 single_simplex_mesh(const std::vector<std::array<P4, 5>>& simplices) {
  SimplexMesh4 m;
  for (const auto& s : simplices) {
    const auto base = static_cast<std::uint32_t>(m.points.size());
    for (const auto& p : s) {
      const auto id = static_cast<SpaceTimeNode>(m.points.size());
      m.points.push_back(p);
      m.keys.push_back({id, id, 0});
      m.values.push_back(0.0);
    }
    m.simplices.push_back({base, base + 1, base + 2, base + 3, base + 4});
    m.simplex_cell.push_back(m.simplices.size() - 1);
  }
  return m;
}

}  // namespace

SimplexMesh4 make_kuhn_plate(const PlateSpec& spec, std::vector<ConstantCell>* constant_cells,
                             std::uint64_t* node_count) {
  const Index3 nd{spec.cells[0] + 1, spec.cells[1] + 1, spec.cells[2] + 1};
  const std::int64_t nn = nd[0] * nd[1] * nd[2];
  const std::int64_t nc = spec.cells[0] * spec.cells[1] * spec.cells[2];
  const std::size_t steps = spec.times.size();
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> jit(-1.0, 1.0);
  std::uniform_int_distribution<int> axis(0, 2), dir(0, 1);

  std::vector<Vec3> nodes(static_cast<std::size_t>(nn));
  for (std::int64_t k = 0; k < nd[2]; ++k)
    for (std::int64_t j = 0; j < nd[1]; ++j)
      for (std::int64_t i = 0; i < nd[0]; ++i) {
        Vec3& x = nodes[static_cast<std::size_t>(structured_node(nd, i, j, k))];
        const std::int64_t ijk[3] = {i, j, k};
        for (int c = 0; c < 3; ++c) {
          x[c] = spec.origin[c] + static_cast<double>(ijk[c]) * spec.spacing[c];
          if (spec.jitter != 0) x[c] += spec.jitter * spec.spacing[c] * jit(rng);
        }
      }
  if (spec.collapse) {
    for (std::int64_t k = 0; k < nd[2]; ++k)
      for (std::int64_t j = 0; j < nd[1]; ++j) {
        // the last layer of cells in x has zero thickness
        nodes[static_cast<std::size_t>(structured_node(nd, nd[0] - 1, j, k))] =
            nodes[static_cast<std::size_t>(structured_node(nd, nd[0] - 2, j, k))];
      }
    for (std::int64_t k = 0; k < nd[2]; ++k)  // the x-edges at y = 0 of the first cells collapse
      nodes[static_cast<std::size_t>(structured_node(nd, 1, 0, k))] =
          nodes[static_cast<std::size_t>(structured_node(nd, 0, 0, k))];
  }

  SimplexMesh4 m;
  m.points.resize(static_cast<std::size_t>(nn) * steps);
  m.keys.resize(m.points.size());
  m.values.assign(m.points.size(), 1.0);
  for (std::size_t s = 0; s < steps; ++s)
    for (std::int64_t n = 0; n < nn; ++n) {
      const std::size_t id = static_cast<std::size_t>(n) + s * static_cast<std::size_t>(nn);
      const Vec3& x = nodes[static_cast<std::size_t>(n)];
      P4 p{x[0], x[1], x[2], spec.times[s]};
      if (spec.ulp_perturb) {
        const int c = axis(rng);
        p[c] = std::nextafter(p[c], dir(rng) ? INFINITY : -INFINITY);
      }
      m.points[id] = p;
      m.keys[id] = {id, id, 0};
    }

  std::array<int, 4> perm{0, 1, 2, 3};
  std::vector<std::array<int, 4>> perms;
  do perms.push_back(perm);
  while (std::next_permutation(perm.begin(), perm.end()));

  for (std::size_t s = 0; s + 1 < steps; ++s)
    for (std::int64_t k = 0; k < spec.cells[2]; ++k)
      for (std::int64_t j = 0; j < spec.cells[1]; ++j)
        for (std::int64_t i = 0; i < spec.cells[0]; ++i) {
          const std::uint64_t cell =
              static_cast<std::uint64_t>(i + spec.cells[0] * (j + spec.cells[1] * k)) +
              s * static_cast<std::uint64_t>(nc);
          for (const auto& pr : perms) {
            // Kuhn path: from the cell's first corner, one unit step along each axis in order.
            std::array<std::uint32_t, 5> simplex{};
            int bits = 0;
            for (int v = 0; v < 5; ++v) {
              if (v > 0) bits |= 1 << pr[v - 1];
              const std::int64_t n = structured_node(nd, i + (bits & 1), j + ((bits >> 1) & 1),
                                                     k + ((bits >> 2) & 1));
              const std::size_t step = s + static_cast<std::size_t>((bits >> 3) & 1);
              simplex[v] = static_cast<std::uint32_t>(static_cast<std::size_t>(n) +
                                                      step * static_cast<std::size_t>(nn));
            }
            // The path simplex has orientation sign(permutation) on a positive grid.
            if (permutation_parity(pr)) std::swap(simplex[3], simplex[4]);
            m.simplices.push_back(simplex);
            m.simplex_cell.push_back(cell);
          }
          if (constant_cells) constant_cells->push_back({cell, spec.times[s + 1] - spec.times[s]});
        }
  if (node_count) *node_count = static_cast<std::uint64_t>(nn);
  return m;
}

std::vector<StressCase> make_stress_cases(std::uint64_t seed, int scale) {
  scale = std::max(scale, 1);
  std::vector<StressCase> out;
  auto plate = [&](const std::string& name, PlateSpec spec, std::array<double, 4> direction,
                   bool constant) {
    StressCase c;
    c.family = name;
    spec.seed = seed;
    std::uint64_t nn = 0;
    std::vector<ConstantCell> cells;
    c.mesh = make_kuhn_plate(spec, &cells, &nn);
    c.options.direction = direction;
    c.options.spatial_node_count = nn;
    if (constant) {
      // Along an axis the fibre through a cell is the cell's extent on that axis.
      const ProjectionFrame f = make_projection_frame(direction);
      if (f.axis < 3)
        for (auto& cc : cells) cc.thickness = spec.spacing[static_cast<std::size_t>(f.axis)];
      c.constant_cells = std::move(cells);
    }
    out.push_back(std::move(c));
  };
  const std::int64_t n = 2 * scale;
  PlateSpec base;
  base.cells = {n + 1, n, n};
  plate("plate", base, {0, 0, 0, 1}, true);
  {
    PlateSpec s = base;
    s.times = {0.25, 1.75, 1.8125, 3.0};
    plate("plate-uneven-times", s, {0, 0, 0, 1}, true);
  }
  {
    PlateSpec s = base;
    s.origin = {std::ldexp(1.0, 30), std::ldexp(1.0, 30), std::ldexp(1.0, 30)};
    s.times = {std::ldexp(1.0, 30), std::ldexp(1.0, 30) + 1};
    plate("plate-offset-2^30", s, {0, 0, 0, 1}, true);
  }
  {
    PlateSpec s = base;
    s.spacing = {1e-9, 1e-9, 1e-9};
    plate("plate-tiny-1e-9", s, {0, 0, 0, 1}, true);
    s.times = {0, 1e-9};
    plate("plate-tiny-1e-9-dt-1e-9", s, {0, 0, 0, 1}, true);
    plate("plate-tiny-1e-9-diagonal", s, {1, 1, 1, 1}, false);
  }
  {
    PlateSpec s = base;
    s.jitter = 0.3;
    plate("plate-curvilinear", s, {0, 0, 0, 1}, true);
    s.jitter = 0.0;
    s.collapse = true;
    plate("plate-collapsed", s, {0, 0, 0, 1}, true);
    s.jitter = 0.2;
    plate("plate-collapsed-curvilinear", s, {0, 0, 0, 1}, true);
  }
  {
    PlateSpec s = base;
    s.ulp_perturb = true;
    plate("plate-1ulp", s, {0, 0, 0, 1}, true);
    s.origin = {std::ldexp(1.0, 30), 0, 0};
    plate("plate-offset-2^30-1ulp", s, {0, 0, 0, 1}, true);
  }
  // Directions that make grid points coincide (axes), lie collinear or coplanar (diagonals).
  plate("plate-along-x", base, {1, 0, 0, 0}, true);
  plate("plate-along-y-negative", base, {0, -1, 0, 0}, true);
  plate("plate-along-xy", base, {1, 1, 0, 0}, false);
  plate("plate-along-xt", base, {1, 0, 0, 1}, false);
  plate("plate-along-xyzt", base, {1, 1, 1, 1}, false);
  plate("plate-along-skew", base, {0.3, -0.2, 0.7, 1}, false);

  std::mt19937_64 rng(seed);
  const int count = 1000 * scale;
  {  // integer lattice {0,1,2}^4: coincident, collinear, coplanar projections and flat simplices
    std::uniform_int_distribution<int> c(0, 2);
    std::vector<std::array<P4, 5>> sx(static_cast<std::size_t>(count));
    for (auto& s : sx)
      for (auto& p : s)
        for (auto& x : p) x = c(rng);
    StressCase cs;
    cs.family = "lattice";
    cs.mesh = single_simplex_mesh(sx);
    out.push_back(cs);
    std::uniform_int_distribution<int> pick(0, 4), axis(0, 3), dir(0, 1);
    for (auto& s : sx) {
      double& x = s[pick(rng)][axis(rng)];
      x = std::nextafter(x, dir(rng) ? INFINITY : -INFINITY);
    }
    cs.family = "lattice-1ulp";
    cs.mesh = single_simplex_mesh(sx);
    out.push_back(cs);
    // A lattice of non-dyadic values (0.1 steps): rounding before any degeneracy test.
    for (auto& s : sx)
      for (auto& p : s)
        for (auto& x : p) x = 0.1 * c(rng);
    cs.family = "lattice-decimal";
    cs.mesh = single_simplex_mesh(sx);
    out.push_back(cs);
  }
  {
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::array<P4, 5>> sx(static_cast<std::size_t>(count));
    for (auto& s : sx)
      for (auto& p : s)
        for (auto& x : p) x = u(rng);
    StressCase cs;
    cs.family = "random";
    cs.mesh = single_simplex_mesh(sx);
    out.push_back(cs);
  }
  {  // one simplex of each class, as in the paper's Figure 2
    StressCase cs;
    cs.family = "classes";
    cs.mesh = single_simplex_mesh({
        {{{0, 0, 0, 0}, {1.5, 0, 0, 2}, {0, 1.5, 0, 2}, {1, 1, 1, 0}, {0, 0, 1.5, 2}}},
        {{{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0.25, 0.25, 0.25, 1}}},
        {{{0, 0, 0, 0}, {2, 0, 0, 1}, {2, 2, 0, 0}, {0, 0, 1, 0}, {0, 2, 0, 1}}},
        {{{0, 0, 0, 0}, {1, 1, 0, 3}, {3, 0, 0, 0}, {0, 3, 0, 0}, {0, 0, 1, 0}}},
        {{{1, 0, 0, 0.5}, {0, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 2}, {0, 0, 1, 0}}},
        {{{0, 0, 0, 0}, {0, 0, 0, 1}, {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}},
        {{{0, 0, 0, 0}, {1, 0, 0, 1}, {0, 1, 0, 2}, {1, 1, 0, 0}, {3, 1, 0, 1}}},
    });
    out.push_back(cs);
  }
  return out;
}

}  // namespace tviv
