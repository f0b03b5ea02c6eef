// Projection stress families that go through extraction (see stress.hpp).
#include <cmath>
#include <memory>
#include <random>

#include "tviv/core/time_series.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/interval_table.hpp"
#include "tviv/validate/stress.hpp"

namespace tviv {
namespace {

RegularGrid regular(Index3 dims, Vec3 origin = {0, 0, 0}, Vec3 spacing = {1, 1, 1}) {
  RegularGrid g;
  g.dims = dims;
  g.origin = origin;
  g.spacing = spacing;
  return g;
}

// Six tetrahedra per cube (Kuhn) of a structured node lattice: a tetrahedral grid.
TetrahedralGrid kuhn_tetrahedra(const RegularGrid& r) {
  TetrahedralGrid t;
  for (std::int64_t n = 0; n < node_count(Grid{r}); ++n) t.points.push_back(node_position(Grid{r}, n));
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (std::int64_t k = 0; k + 1 < r.dims[2]; ++k)
    for (std::int64_t j = 0; j + 1 < r.dims[1]; ++j)
      for (std::int64_t i = 0; i + 1 < r.dims[0]; ++i)
        for (const auto& p : perms) {
          std::array<std::int64_t, 4> tet{};
          int bits = 0;
          for (int v = 0; v < 4; ++v) {
            if (v > 0) bits |= 1 << p[v - 1];
            tet[v] = structured_node(r.dims, i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1));
          }
          t.tets.push_back(tet);
        }
  return t;
}

}  // namespace

std::vector<StressCase> make_extraction_stress_cases(std::uint64_t seed, int scale) {
  scale = std::max(scale, 1);
  std::vector<StressCase> out;
  const auto cube_table = make_interval_table(make_cube(4));
  const auto prism_table = make_interval_table(make_prism(make_simplex(3)));
  auto add = [&](const std::string& name, Grid grid, std::vector<double> times,
                 std::vector<std::vector<double>> fields, double alpha, double beta) {
    const TimeSeries series = make_in_memory_series(grid, times, std::move(fields), name);
    ExtractTables tables;
    tables.cube4 = cube_table.get();
    tables.prism = prism_table.get();
    ExtractOptions o;
    o.alpha = alpha;
    o.beta = beta;
    o.parallel = false;
    StressCase c;
    c.family = name;
    c.mesh = extract_interval_volume(series, tables, o);
    c.options.spatial_node_count = static_cast<std::uint64_t>(node_count(series.grid()));
    c.constant_cells = fully_inside_cells(series, alpha, beta);
    out.push_back(std::move(c));
  };
  std::mt19937_64 rng(seed);
  const std::int64_t n = 4 + 2 * scale;
  const RegularGrid base = regular({n, n - 1, n - 2});
  const std::size_t nn = static_cast<std::size_t>(node_count(Grid{base}));
  auto field = [&](auto f) {
    std::vector<double> v(nn);
    for (std::size_t i = 0; i < nn; ++i) v[i] = f(node_position(Grid{base}, static_cast<std::int64_t>(i)), i);
    return v;
  };
  std::uniform_int_distribution<int> digit(0, 4);
  // Integers 0..4 with [1, 3]: about 40 % of the nodes sit exactly on an isovalue.
  std::vector<std::vector<double>> ints;
  for (int s = 0; s < 3; ++s) ints.push_back(field([&](Vec3, std::size_t) { return double(digit(rng)); }));
  add("extract-isovalue-ties", base, {0, 1, 2}, ints, 1.0, 3.0);
  {  // plateaus: blocks of constant 2 (inside) and 5 (= beta) moving over time, 0 elsewhere
    std::vector<std::vector<double>> f;
    for (int s = 0; s < 3; ++s)
      f.push_back(field([&](Vec3 x, std::size_t) {
        if (x[0] >= 1 + s && x[0] <= 3 + s) return 2.0;
        if (x[1] >= 2) return 5.0;
        return 0.0;
      }));
    add("extract-plateau", base, {0, 0.5, 2}, f, 2.0, 5.0);
  }
  add("extract-constant-plate", base, {0, 1}, {field([](Vec3, std::size_t) { return 1.0; }),
                                             field([](Vec3, std::size_t) { return 1.5; })},
      0.0, 2.0);
  {
    auto lin = [&](double t) {
      return field([t](Vec3 x, std::size_t) { return x[0] + 0.7 * x[1] - 0.3 * x[2] + 2.0 * t; });
    };
    add("extract-linear", base, {0, 1, 2}, {lin(0), lin(1), lin(2)}, 1.5, 4.25);
    out.back().linear = LinearField{{1.0, 0.7, -0.3, 2.0}, 0.0, 1.5, 4.25, {0, 1, 2},
                                    static_cast<std::uint64_t>(cell_count(Grid{base}))};
  }
  {  // values one ulp either side of the isovalues
    std::vector<std::vector<double>> f = ints;
    std::uniform_int_distribution<int> dir(0, 2);
    for (auto& v : f)
      for (double& x : v) {
        const int d = dir(rng);
        if (d == 1) x = std::nextafter(x, INFINITY);
        if (d == 2) x = std::nextafter(x, -INFINITY);
      }
    add("extract-isovalue-1ulp", base, {0, 1, 2}, f, 1.0, 3.0);
  }
  add("extract-offset-2^30",
      regular(base.dims, {std::ldexp(1.0, 30), std::ldexp(1.0, 30), std::ldexp(1.0, 30)}), {0, 1, 2},
      ints, 1.0, 3.0);
  add("extract-tiny-1e-9", regular(base.dims, {0, 0, 0}, {1e-9, 1e-9, 1e-9}), {0, 1e-9, 2e-9},
      ints, 1.0, 3.0);
  {  // curvilinear: jittered nodes, including one collapsed cell
    CurvilinearGrid cg;
    cg.dims = base.dims;
    std::uniform_real_distribution<double> jit(-0.3, 0.3);
    for (std::size_t i = 0; i < nn; ++i) {
      Vec3 x = node_position(Grid{base}, static_cast<std::int64_t>(i));
      for (double& c : x) c += jit(rng);
      cg.points.push_back(x);
    }
    cg.points[1] = cg.points[0];  // the first cell's first x-edge collapses
    std::vector<std::vector<double>> f;
    for (int s = 0; s < 2; ++s)
      f.push_back(field([&](Vec3 x, std::size_t) {
        return std::sin(x[0] + s) + std::cos(1.3 * x[1]) + 0.5 * x[2];
      }));
    add("extract-curvilinear", cg, {0, 1}, f, 0.2, 1.1);
  }
  {
    const TetrahedralGrid tg = kuhn_tetrahedra(base);
    add("extract-tetrahedral", tg, {0, 1, 2}, ints, 1.0, 3.0);
  }
  return out;
}

}  // namespace tviv
