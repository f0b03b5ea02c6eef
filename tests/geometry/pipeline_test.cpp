// The pipeline API (geometry/pipeline.hpp): the right table for each grid kind, pairs that are
// self-contained yet join back to the whole volume exactly, per-pair projection equal to the
// whole-volume projection tet by tet, the run-time kernel dispatch, and the spatial node count
// that keeps the structural shortcut on.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

TimeSeries wavy_series(int steps) {
  std::vector<double> times;
  for (int k = 0; k < steps; ++k) times.push_back(0.25 * k);
  return test::series_of(test::box(10, 1.1), times, [](const Vec3& p, double t) {
    return std::sin(6 * p[0] + 3 * t) + std::cos(5 * p[1]) * p[2];
  });
}

struct Case {
  const char* name;
  TimeSeries series;
  double alpha, beta;
};

std::vector<Case> make_cases() {
  SyntheticOptions small;
  small.steps = 4;
  small.dims = {9, 9, 9};
  SyntheticOptions tet;
  tet.steps = 3;
  tet.tet_max_volume = 0.01;
  return {{"regular", wavy_series(5), -0.3, 0.4},
          {"curvilinear", make_synthetic_series("tapered-cylinder", small), 0.7, 0.9},
          {"tetrahedral", make_synthetic_series("tet-box", tet), 20, 40}};
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = make_cases();  // made once per test program
  return c;
}

// The whole volume rebuilt from the pairs through global_point.
SimplexMesh4 join(const std::vector<PairVolume>& pairs) {
  SimplexMesh4 m;
  if (!pairs.empty()) m.origin = pairs.front().mesh.origin;
  for (const auto& p : pairs) {
    EXPECT_EQ(p.mesh.origin, m.origin);  // one origin for every pair
    for (std::size_t i = 0; i < p.mesh.points.size(); ++i) {
      const std::uint64_t g = p.global_point[i];
      if (g < m.points.size()) {
        EXPECT_EQ(m.points[g], p.mesh.points[i]);  // a shared point: the same bits
        EXPECT_EQ(m.keys[g], p.mesh.keys[i]);
        continue;
      }
      EXPECT_EQ(g, m.points.size()) << "points must appear in global order";
      m.points.push_back(p.mesh.points[i]);
      m.keys.push_back(p.mesh.keys[i]);
      m.values.push_back(p.mesh.values[i]);
    }
    for (const auto& s : p.mesh.simplices) {
      std::array<std::uint32_t, 5> g{};
      for (int v = 0; v < 5; ++v) g[v] = static_cast<std::uint32_t>(p.global_point[s[v]]);
      m.simplices.push_back(g);
    }
    m.simplex_cell.insert(m.simplex_cell.end(), p.mesh.simplex_cell.begin(),
                          p.mesh.simplex_cell.end());
  }
  return m;
}

TEST(Pipeline, TablesFollowTheCellKind) {
  for (const auto& c : cases()) {
    const GridTables t = make_grid_tables(c.series.grid());
    const int expected = cell_kind(c.series.grid()) == CellKind::Hexahedron ? 16 : 8;
    EXPECT_EQ(t.interval->polytope().vertex_count(), expected) << c.name;
    const ExtractTables v = t.view();
    EXPECT_EQ(v.cube4 != nullptr, expected == 16) << c.name;
    EXPECT_EQ(v.prism != nullptr, expected == 8) << c.name;
    EXPECT_EQ(make_slice_table(c.series.grid())->polytope().vertex_count(),
              expected == 16 ? 8 : 4)
        << c.name;
  }
}

TEST(Pipeline, PairsAreSelfContainedAndJoinToTheWholeVolume) {
  for (const auto& c : cases()) {
    const GridTables tables = make_grid_tables(c.series.grid());
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    const SimplexMesh4 whole = extract_interval_volume(c.series, tables.view(), eo);
    ASSERT_GT(whole.simplices.size(), 100u) << c.name;
    std::vector<PairVolume> pairs;
    stream_pair_volumes(c.series, tables, eo, [&](const PairVolume& p) {
      EXPECT_EQ(p.pair_count, c.series.step_count() - 1);
      EXPECT_EQ(p.pair_index, pairs.size());
      EXPECT_EQ(p.step, pairs.size());
      EXPECT_EQ(p.global_point.size(), p.mesh.points.size());
      for (const auto& s : p.mesh.simplices)
        for (auto v : s) EXPECT_LT(v, p.mesh.points.size()) << c.name;
      // Every point of a pair is used by it (no dead points to project).
      std::vector<char> used(p.mesh.points.size(), 0);
      for (const auto& s : p.mesh.simplices)
        for (auto v : s) used[v] = 1;
      std::size_t unused = 0;
      for (char u : used) unused += !u;
      EXPECT_EQ(unused, 0u) << c.name << " pair " << p.step;
      pairs.push_back(p);
    });
    EXPECT_EQ(pairs.size(), c.series.step_count() - 1) << c.name;
    EXPECT_TRUE(identical(whole, join(pairs))) << c.name;
  }
}

TEST(Pipeline, StreamedProjectionEqualsTheWholeProjectionTetByTet) {
  for (const auto& c : cases()) {
    const GridTables tables = make_grid_tables(c.series.grid());
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    const ProjectOptions po = projection_options(c.series.grid());
    const SimplexMesh4 whole = extract_interval_volume(c.series, tables.view(), eo);
    ProjectStats whole_stats;
    const ThickTetMesh all = project_simplices(whole, po, ProjectionKernel::filtered, &whole_stats);
    ProjectStats total;
    std::size_t tet = 0, simplex_base = 0;
    stream_projection(
        c.series, tables, eo, po, ProjectionKernel::filtered,
        [&](const ProjectedPair& p) {
          for (std::size_t i = 0; i < p.tets.tets.size(); ++i, ++tet) {
            ASSERT_LT(tet, all.tets.size());
            EXPECT_EQ(p.tets.tet_class[i], all.tet_class[tet]);
            EXPECT_EQ(p.tets.tet_source[i] + simplex_base, all.tet_source[tet]);
            for (int v = 0; v < 4; ++v) {
              const auto a = p.tets.tets[i][v], b = all.tets[tet][v];
              EXPECT_EQ(p.tets.points[a], all.points[b]);
              EXPECT_EQ(p.tets.t[a], all.t[b]);
              EXPECT_EQ(p.tets.dt[a], all.dt[b]);
            }
          }
          simplex_base += p.volume->mesh.simplices.size();
        },
        nullptr, &total);
    EXPECT_EQ(tet, all.tets.size()) << c.name;
    EXPECT_EQ(total.simplices, whole_stats.simplices) << c.name;
    EXPECT_EQ(total.class_count, whole_stats.class_count) << c.name;
    EXPECT_EQ(total.shortcut_decided, whole_stats.shortcut_decided) << c.name;
  }
}

TEST(Pipeline, ProjectionOptionsKeepTheStructuralShortcutOn) {
  const TimeSeries s = wavy_series(3);
  const SimplexMesh4 m = extract_series(s, -0.3, 0.4);
  ProjectStats with, without;
  project_simplices(m, projection_options(s.grid()), ProjectionKernel::filtered, &with);
  project_simplices(m, ProjectOptions{}, ProjectionKernel::filtered, &without);  // count unset
  EXPECT_GT(with.shortcut_decided, 0u);
  EXPECT_EQ(without.shortcut_decided, 0u);
  EXPECT_EQ(with.class_count, without.class_count);
}

TEST(Pipeline, KernelsDispatchAtRunTime) {
  EXPECT_EQ(parse_projection_kernel("filtered"), ProjectionKernel::filtered);
  EXPECT_EQ(parse_projection_kernel("exact"), ProjectionKernel::exact);
  EXPECT_EQ(parse_projection_kernel("naive"), ProjectionKernel::naive);
  EXPECT_THROW(parse_projection_kernel("epick"), InputError);
  for (auto k : {ProjectionKernel::filtered, ProjectionKernel::exact, ProjectionKernel::naive})
    EXPECT_EQ(parse_projection_kernel(to_string(k)), k);
  // Each name reaches its own template: the kernels agree on the classes of this volume but the
  // exact kernel constructs R exactly, so the classification calls match the templates'.
  const TimeSeries s = wavy_series(3);
  SimplexMesh4 m = extract_series(s, -0.3, 0.4);
  m.simplices.resize(400);  // the exact kernel is slow; 400 simplices name every class here
  m.simplex_cell.resize(400);
  ProjectOptions po = projection_options(s.grid());
  po.structural_shortcut = false;
  for (auto k : {ProjectionKernel::filtered, ProjectionKernel::exact, ProjectionKernel::naive}) {
    ProjectStats a, b;
    const auto runtime = classify_simplices(m, po, k, &a);
    const auto templ = k == ProjectionKernel::exact ? classify_simplices<ExactConstructionsKernel>(m, po, &b)
                       : k == ProjectionKernel::naive ? classify_simplices<NaiveDoubleKernel>(m, po, &b)
                                                      : classify_simplices<FilteredExactKernel>(m, po, &b);
    ASSERT_EQ(runtime.size(), templ.size());
    for (std::size_t i = 0; i < runtime.size(); ++i) {
      EXPECT_EQ(runtime[i].cls, templ[i].cls);
      EXPECT_EQ(runtime[i].dt, templ[i].dt);  // bit-identical: the same template ran
    }
  }
}

TEST(Pipeline, AssemblerRefusesAPointOlderThanThePreviousPair) {
  // Negative control for the invariant the flat memory rests on.
  ExtractedPiece a;
  a.step = 0;
  a.first_point = 0;
  a.mesh.points.assign(5, {0, 0, 0, 0});
  a.mesh.simplices.push_back({0, 1, 2, 3, 4});
  ExtractedPiece b = a;
  b.step = 1;
  b.first_point = 5;
  b.mesh.simplices = {{5, 6, 7, 8, 9}};
  ExtractedPiece c = b;
  c.step = 2;
  c.first_point = 10;
  c.mesh.simplices = {{0, 10, 11, 12, 13}};  // point 0 belongs to two pairs back
  PairAssembler asm_ok(3);
  asm_ok.add(a);
  asm_ok.add(b);
  EXPECT_THROW(asm_ok.add(c), std::logic_error);
}

}  // namespace
}  // namespace tviv
