// The pipeline API (geometry/pipeline.hpp): the right table for each grid kind, pairs that are
// self-contained yet join back to the whole volume exactly, per-pair projection equal to the
// whole-volume projection tet by tet, the run-time kernel dispatch, and the spatial node count
// that keeps the structural shortcut on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tviv/core/error.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/slice.hpp"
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

// --- Boundary pieces and slices per pair ---

// A piece's cells as oriented tuples of global points: each cell's vertices sorted, with the
// parity of the sort (so a flipped cell differs), the list sorted.
template <std::size_t N>
std::vector<std::pair<std::array<std::uint64_t, N>, int>> oriented_cells(
    const std::vector<std::array<std::uint32_t, N>>& cells, const std::vector<std::uint64_t>& global) {
  std::vector<std::pair<std::array<std::uint64_t, N>, int>> out;
  for (const auto& c : cells) {
    std::array<std::uint64_t, N> g{};
    for (std::size_t i = 0; i < N; ++i) g[i] = global.at(c[i]);
    int parity = 0;
    for (std::size_t a = 0; a < N; ++a)
      for (std::size_t b = 0; b + 1 < N - a; ++b)
        if (g[b] > g[b + 1]) {
          std::swap(g[b], g[b + 1]);
          parity ^= 1;
        }
    out.emplace_back(g, parity);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Pieces gathered over the pairs: every cell in global points, and each piece point checked to
// be its global point's (same bits for x, y, z, t and f).
struct MergedPieces {
  std::vector<std::pair<std::array<std::uint64_t, 4>, int>> iso_alpha, iso_beta, volume_start,
      volume_end;
  std::vector<std::pair<std::array<std::uint64_t, 3>, int>> surface_alpha_start,
      surface_beta_start, surface_alpha_end, surface_beta_end;
  std::uint64_t boundary_facets = 0, grid_facets = 0, unclassified_facets = 0;
};

template <class T>
void append(std::vector<T>& a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

void check_points(const TetMesh4& piece, const std::vector<std::uint64_t>& global,
                  const SimplexMesh4& whole) {
  ASSERT_EQ(piece.points.size(), global.size());
  for (std::size_t i = 0; i < global.size(); ++i) {
    EXPECT_EQ(piece.points[i], whole.points.at(global[i]));
    EXPECT_EQ(piece.f[i], whole.values.at(global[i]));
  }
}
template <class Mesh3>
void check_points(const Mesh3& piece, const std::vector<std::uint64_t>& global,
                  const SimplexMesh4& whole) {
  ASSERT_EQ(piece.points.size(), global.size());
  for (std::size_t i = 0; i < global.size(); ++i) {
    const auto& p = whole.points.at(global[i]);
    EXPECT_EQ(piece.points[i], (std::array<double, 3>{p[0], p[1], p[2]}));
    EXPECT_EQ(piece.t[i], p[3]);
    EXPECT_EQ(piece.f[i], whole.values.at(global[i]));
  }
}

void merge(MergedPieces& m, const BoundaryPieces& p, const BoundaryGlobalPoints& g,
           const SimplexMesh4& whole) {
  check_points(p.iso_alpha, g.iso_alpha, whole);
  check_points(p.iso_beta, g.iso_beta, whole);
  check_points(p.volume_start, g.volume_start, whole);
  check_points(p.volume_end, g.volume_end, whole);
  check_points(p.surface_alpha_start, g.surface_alpha_start, whole);
  check_points(p.surface_beta_start, g.surface_beta_start, whole);
  check_points(p.surface_alpha_end, g.surface_alpha_end, whole);
  check_points(p.surface_beta_end, g.surface_beta_end, whole);
  append(m.iso_alpha, oriented_cells(p.iso_alpha.tets, g.iso_alpha));
  append(m.iso_beta, oriented_cells(p.iso_beta.tets, g.iso_beta));
  append(m.volume_start, oriented_cells(p.volume_start.tets, g.volume_start));
  append(m.volume_end, oriented_cells(p.volume_end.tets, g.volume_end));
  append(m.surface_alpha_start, oriented_cells(p.surface_alpha_start.triangles, g.surface_alpha_start));
  append(m.surface_beta_start, oriented_cells(p.surface_beta_start.triangles, g.surface_beta_start));
  append(m.surface_alpha_end, oriented_cells(p.surface_alpha_end.triangles, g.surface_alpha_end));
  append(m.surface_beta_end, oriented_cells(p.surface_beta_end.triangles, g.surface_beta_end));
  m.boundary_facets += p.boundary_facets;
  m.grid_facets += p.grid_facets;
  m.unclassified_facets += p.unclassified_facets;
}

void sort_all(MergedPieces& m) {
  for (auto* v : {&m.iso_alpha, &m.iso_beta, &m.volume_start, &m.volume_end})
    std::sort(v->begin(), v->end());
  for (auto* v : {&m.surface_alpha_start, &m.surface_beta_start, &m.surface_alpha_end,
                  &m.surface_beta_end})
    std::sort(v->begin(), v->end());
}

// The whole volume's pieces in the same form (their points are the mesh's vertices).
MergedPieces whole_pieces(const SimplexMesh4& whole, const BoundaryClassifier& cls) {
  BoundaryPointSources src;
  const BoundaryPieces p = extract_boundary_pieces(whole, cls, &src);
  auto widen = [](const std::vector<std::uint32_t>& v) {
    return std::vector<std::uint64_t>(v.begin(), v.end());
  };
  const BoundaryGlobalPoints g{widen(src.iso_alpha),           widen(src.iso_beta),
                               widen(src.volume_start),        widen(src.volume_end),
                               widen(src.surface_alpha_start), widen(src.surface_beta_start),
                               widen(src.surface_alpha_end),   widen(src.surface_beta_end)};
  MergedPieces m;
  merge(m, p, g, whole);
  sort_all(m);
  return m;
}

void expect_same(const MergedPieces& a, const MergedPieces& b, const std::string& what) {
  EXPECT_EQ(a.iso_alpha, b.iso_alpha) << what;
  EXPECT_EQ(a.iso_beta, b.iso_beta) << what;
  EXPECT_EQ(a.volume_start, b.volume_start) << what;
  EXPECT_EQ(a.volume_end, b.volume_end) << what;
  EXPECT_EQ(a.surface_alpha_start, b.surface_alpha_start) << what;
  EXPECT_EQ(a.surface_beta_start, b.surface_beta_start) << what;
  EXPECT_EQ(a.surface_alpha_end, b.surface_alpha_end) << what;
  EXPECT_EQ(a.surface_beta_end, b.surface_beta_end) << what;
  EXPECT_EQ(a.boundary_facets, b.boundary_facets) << what;
  EXPECT_EQ(a.grid_facets, b.grid_facets) << what;
  EXPECT_EQ(a.unclassified_facets, b.unclassified_facets) << what;
}

TEST(Pipeline, PairBoundaryPiecesJoinToTheWholeVolumePieces) {
  for (const auto& c : cases()) {
    const GridTables tables = make_grid_tables(c.series.grid());
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    const SimplexMesh4 whole = extract_interval_volume(c.series, tables.view(), eo);
    const std::size_t last = c.series.step_count() - 1;
    const BoundaryClassifier cls(c.series.grid_ptr(), 0, last, c.alpha, c.beta);
    const MergedPieces expected = whole_pieces(whole, cls);
    ASSERT_GT(expected.iso_alpha.size(), 10u) << c.name;  // (the cylinder has no beta part)
    ASSERT_GT(expected.volume_start.size() + expected.volume_end.size(), 10u) << c.name;
    ASSERT_GT(expected.surface_alpha_start.size() + expected.surface_beta_end.size(), 10u) << c.name;
    EXPECT_EQ(expected.unclassified_facets, 0u) << c.name;

    MergedPieces merged;
    std::uint64_t each_pair_alone = 0;  // boundary facets of every pair taken as a volume alone
    std::size_t pairs = 0;
    stream_boundary_pieces(c.series, tables, eo, [&](const PairBoundary& b) {
      const PairVolume& pair = *b.volume;
      if (pair.step != 0) {
        EXPECT_TRUE(b.pieces.volume_start.tets.empty()) << c.name << " pair " << pair.step;
        EXPECT_TRUE(b.pieces.surface_alpha_start.triangles.empty()) << c.name;
      }
      if (pair.step + 1 != last) {
        EXPECT_TRUE(b.pieces.volume_end.tets.empty()) << c.name << " pair " << pair.step;
        EXPECT_TRUE(b.pieces.surface_beta_end.triangles.empty()) << c.name;
      }
      merge(merged, b.pieces, b.global_point, whole);
      each_pair_alone += extract_boundary_pieces(pair.mesh, cls).boundary_facets;
      ++pairs;
    });
    sort_all(merged);
    EXPECT_EQ(pairs, last) << c.name;
    expect_same(merged, expected, c.name);
    // The faces on interior steps matter: a pair alone has them as boundary.
    EXPECT_GT(each_pair_alone, expected.boundary_facets) << c.name;
  }
}

// A crack on an interior step: a simplex of the second pair on t_1 taken out. Its neighbour in
// the first pair now has a face used once in all, which only the next pair can tell (it is
// held, then given as a boundary face of the second pair's pieces), and the crack shows as
// unclassified facets, as on the whole volume.
TEST(Pipeline, PairBoundaryPiecesSeeACrackOnAnInteriorStep) {
  const Case& c = cases().front();
  const GridTables tables = make_grid_tables(c.series.grid());
  const ExtractOptions eo = interval_options(c.alpha, c.beta);
  std::vector<PairVolume> pairs;
  stream_pair_volumes(c.series, tables, eo, [&](const PairVolume& p) { pairs.push_back(p); });
  ASSERT_GE(pairs.size(), 3u);
  const auto nodes = static_cast<SpaceTimeNode>(node_count(c.series.grid()));
  auto on_step = [&](const SimplexMesh4& m, std::uint32_t v, std::size_t step) {
    return m.keys[v].a / nodes == step && m.keys[v].b / nodes == step;
  };
  // The first simplex of pair 1 with four vertices on step 1.
  SimplexMesh4& m1 = pairs[1].mesh;
  std::size_t cut = m1.simplices.size();
  for (std::size_t s = 0; s < m1.simplices.size() && cut == m1.simplices.size(); ++s) {
    int on = 0;
    for (std::uint32_t v : m1.simplices[s]) on += on_step(m1, v, 1);
    if (on >= 4) cut = s;
  }
  ASSERT_LT(cut, m1.simplices.size());
  m1.simplices.erase(m1.simplices.begin() + static_cast<std::ptrdiff_t>(cut));
  m1.simplex_cell.erase(m1.simplex_cell.begin() + static_cast<std::ptrdiff_t>(cut));
  for (auto& p : pairs) p.piece = nullptr;  // the copies' raw pieces are gone

  const SimplexMesh4 whole = join(pairs);
  const BoundaryClassifier cls(c.series.grid_ptr(), 0, pairs.size(), c.alpha, c.beta);
  const MergedPieces expected = whole_pieces(whole, cls);
  EXPECT_GT(expected.unclassified_facets, 0u);
  PairBoundaryExtractor extractor(c.series.grid_ptr(), 0, pairs.size(), c.alpha, c.beta);
  MergedPieces merged;
  for (const auto& p : pairs) {
    const PairBoundary& b = extractor.add(p);
    merge(merged, b.pieces, b.global_point, whole);
  }
  sort_all(merged);
  expect_same(merged, expected, "cracked");
}

// The slice at c from the pair slice_pair_step names is the whole volume's, bit for bit: at a
// time inside a pair, at an interior step (the later pair), at the first and at the last time.
TEST(Pipeline, SliceOfThePairEqualsTheWholeVolumeSlice) {
  for (const auto& c : cases()) {
    const GridTables tables = make_grid_tables(c.series.grid());
    const ExtractOptions eo = interval_options(c.alpha, c.beta);
    const SimplexMesh4 whole = extract_interval_volume(c.series, tables.view(), eo);
    const std::size_t last = c.series.step_count() - 1;
    const double t1 = c.series.time(0), t2 = c.series.time(last);
    std::vector<PairVolume> pairs;
    stream_pair_volumes(c.series, tables, eo, [&](const PairVolume& p) { pairs.push_back(p); });
    const double mid = 0.5 * (c.series.time(0) + c.series.time(1));
    const std::vector<std::pair<double, std::size_t>> times = {
        {t1, 0}, {mid, 0}, {c.series.time(1), 1}, {c.series.time(last - 1), last - 1}, {t2, last - 1}};
    for (const auto& [time, step] : times) {
      SCOPED_TRACE(std::string(c.name) + " at " + std::to_string(time));
      ASSERT_EQ(slice_pair_step(c.series, eo, time), step);
      SliceStats ws, ps;
      const TetMesh3 w = slice_at_time(whole, time, t1, t2, &ws);
      const TetMesh3 p = slice_at_time(pairs[step].mesh, time, t1, t2, &ps);
      EXPECT_GT(w.tets.size(), 10u);
      EXPECT_EQ(p.points, w.points);
      EXPECT_EQ(p.t, w.t);
      EXPECT_EQ(p.f, w.f);
      EXPECT_EQ(p.tets, w.tets);
      EXPECT_EQ(ps.simplices_cut, ws.simplices_cut);
      EXPECT_EQ(ps.degenerate_dropped, ws.degenerate_dropped);
    }
    EXPECT_THROW(slice_pair_step(c.series, eo, t2 + 1), InputError);
    EXPECT_THROW(slice_pair_step(c.series, eo, std::nan("")), InputError);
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
