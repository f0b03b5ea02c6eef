// Time slices and boundary pieces of the 4D interval volume, and the .tv4 / .vtu outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "test_support.hpp"
#include "volume_fixtures.hpp"
#include "tviv/core/error.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/slice.hpp"

namespace tviv {
namespace {

using test::box;
using test::series_of;

// See extract_volume_test.cpp: closed-form volumes against sums of ~1e4 simplex volumes.
constexpr double kTol = 1e-9;

SimplexMesh4 extract(const TimeSeries& s, double alpha, double beta) {
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  return extract_interval_volume(s, ExtractTables{&test::cube4_table(), &test::prism_table()}, o);
}

double smooth(const Vec3& p, double t) {
  return std::sin(5 * p[0] + 2 * t) + std::cos(4 * p[1]) * p[2] + 0.3 * t;
}

// Every triangle of a tet mesh used once or twice; twice with opposite orientation.
void expect_conforming(const TetMesh3& m) {
  std::map<std::array<std::uint32_t, 3>, std::vector<int>> faces;
  for (const auto& t : m.tets)
    for (int o = 0; o < 4; ++o) {
      std::array<std::uint32_t, 3> f;
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != o) f[n++] = t[i];
      int parity = o & 1;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b + 1 < 3 - a; ++b)
          if (f[b] > f[b + 1]) {
            std::swap(f[b], f[b + 1]);
            parity ^= 1;
          }
      faces[f].push_back(parity);
    }
  for (const auto& [f, uses] : faces) {
    ASSERT_LE(uses.size(), 2u);
    if (uses.size() == 2) EXPECT_NE(uses[0], uses[1]);
  }
}

TEST(ExtractSlice, LinearFieldSliceAtANonIntegralTime) {
  // f = x + t, [0.45, 0.95] (no node value equal to an isovalue): at t = 0.3 the slice is
  // 0.15 <= x <= 0.65, volume 0.5.
  const auto s = series_of(box(6), {0.0, 1.0}, [](const Vec3& p, double t) { return p[0] + t; });
  const auto m = extract(s, 0.45, 0.95);
  SliceStats st;
  const TetMesh3 slice = slice_at_time(m, 0.3, 0.0, 1.0, &st);
  EXPECT_NEAR(total_volume3(slice), 0.5, 0.5 * kTol);
  for (const auto& t : slice.tets)
    EXPECT_GT(tet_volume3(slice.points[t[0]], slice.points[t[1]], slice.points[t[2]], slice.points[t[3]]), 0);
  for (double t : slice.t) EXPECT_EQ(t, 0.3);
  for (std::size_t i = 0; i < slice.f.size(); ++i) {
    // f is interpolated linearly, so it equals x + 0.3 at every slice point (to rounding).
    EXPECT_NEAR(slice.f[i], slice.points[i][0] + 0.3, 1e-12);
  }
  expect_conforming(slice);
}

TEST(ExtractSlice, SliceAtAStepEqualsThe3DTableVolume) {
  const auto s = series_of(box(8), {0.0, 0.4, 1.0}, smooth);
  const auto m = extract(s, 0.1, 0.9);
  for (std::size_t k = 0; k < 3; ++k) {
    const double t = s.time(k);
    const TetMesh3 slice = slice_at_time(m, t, 0.0, 1.0);
    const TetMesh3 direct = extract_interval_volume_3d(s.grid(), s.values(k), 0.1, 0.9, test::cube3_table(), t);
    ASSERT_GT(direct.tets.size(), 100u);
    EXPECT_NEAR(total_volume3(slice), total_volume3(direct), kTol) << "step " << k;
    EXPECT_EQ(slice.tets.size(), direct.tets.size()) << "step " << k;
    expect_conforming(slice);
  }
  // Between steps: conforming, and the slice volume is continuous in c.
  const double a = total_volume3(slice_at_time(m, 0.4 - 1e-9, 0.0, 1.0));
  const double b = total_volume3(slice_at_time(m, 0.4, 0.0, 1.0));
  EXPECT_NEAR(a, b, 1e-6);
  expect_conforming(slice_at_time(m, 0.7123, 0.0, 1.0));
}

TEST(ExtractSlice, TetrahedralGridSliceAtAStep) {
  TetrahedralGrid tg;
  const RegularGrid r = box(4);
  for (std::int64_t i = 0; i < node_count(r); ++i) tg.points.push_back(node_position(r, i));
  // 6 Kuhn tets per cube with scrambled vertex order (the extraction sorts them).
  for (std::int64_t c = 0; c < cell_count(r); ++c) {
    std::array<std::int64_t, 8> n;
    cell_nodes(r, c, n);
    const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
    for (const auto& p : perms) {
      const int a = p[0], b = a | p[1], d = b | p[2];
      tg.tets.push_back({n[d], n[0], n[b], n[a]});
    }
  }
  const auto s = series_of(tg, {0.0, 1.0}, smooth);
  const auto m = extract(s, 0.1, 0.9);
  const TetMesh3 slice = slice_at_time(m, 1.0, 0.0, 1.0);
  const TetMesh3 direct = extract_interval_volume_3d(s.grid(), s.values(1), 0.1, 0.9, test::tet3_table(), 1.0);
  EXPECT_NEAR(total_volume3(slice), total_volume3(direct), kTol);
  expect_conforming(slice);
}

TEST(ExtractSlice, OutsideTheTimeRangeIsAnInputError) {
  const auto s = series_of(box(3), {0.0, 1.0}, [](const Vec3&, double) { return 1.0; });
  const auto m = extract(s, 0.0, 2.0);
  EXPECT_THROW(slice_at_time(m, 1.5, 0.0, 1.0), InputError);
  EXPECT_THROW(slice_at_time(m, std::nan(""), 0.0, 1.0), InputError);
}

TEST(ExtractBoundary, PiecesOfALinearSlab) {
  // f = x + t on [0,1]^3 x [0,1], [0.45, 0.95] (no ties with node values): at t = 0 the volume
  // is 0.45 <= x <= 0.95 (0.5), at t = 1 it is empty; the alpha surface at t = 0 is the square
  // x = 0.45.
  const auto s = series_of(box(6), {0.0, 1.0}, [](const Vec3& p, double t) { return p[0] + t; });
  const auto m = extract(s, 0.45, 0.95);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, 0.45, 0.95);
  const BoundaryPieces b = extract_boundary_pieces(m, cls);
  EXPECT_EQ(b.unclassified_facets, 0u);
  EXPECT_NEAR(total_volume3(b.volume_start), 0.5, kTol);
  EXPECT_NEAR(total_volume3(b.volume_end), 0.0, kTol);
  double area = 0;
  for (const auto& t : b.surface_alpha_start.triangles) {
    const auto &p = b.surface_alpha_start.points[t[0]], &q = b.surface_alpha_start.points[t[1]],
               &r = b.surface_alpha_start.points[t[2]];
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    EXPECT_NEAR(p[0], 0.45, 1e-15);
    // Outward from the volume x >= 0.5 is -x.
    EXPECT_LT(c[0], 0);
  }
  EXPECT_NEAR(area, 1.0, kTol);
  EXPECT_GT(b.surface_beta_start.triangles.size(), 0u);  // x = 0.95 at t = 0
  EXPECT_EQ(b.surface_alpha_end.triangles.size(), 0u);
  // The isosurface f = alpha in 4D: the 3-volume of {x + t = 0.45} in the box, 0.45 sqrt(2).
  double vol3 = 0;
  for (const auto& t : b.iso_alpha.tets) {
    double e[3][4];
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 4; ++c) e[i][c] = b.iso_alpha.points[t[i + 1]][c] - b.iso_alpha.points[t[0]][c];
    double g[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        g[i][j] = 0;
        for (int c = 0; c < 4; ++c) g[i][j] += e[i][c] * e[j][c];
      }
    const double det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
                       g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0]) +
                       g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
    vol3 += std::sqrt(std::max(0.0, det)) / 6.0;
  }
  EXPECT_NEAR(vol3, std::sqrt(2.0) * 0.45, 1e-9);
  for (double f : b.iso_alpha.f) EXPECT_EQ(f, 0.45);
}

TEST(ExtractBoundary, VolumeAtT1EqualsTheSliceAndThe3DTable) {
  const auto s = series_of(box(7), {0.0, 0.5}, smooth);
  const auto m = extract(s, 0.1, 0.9);
  const BoundaryClassifier cls(s.grid_ptr(), 0, 1, 0.1, 0.9);
  const BoundaryPieces b = extract_boundary_pieces(m, cls);
  EXPECT_EQ(b.unclassified_facets, 0u);
  const TetMesh3 direct0 = extract_interval_volume_3d(s.grid(), s.values(0), 0.1, 0.9, test::cube3_table());
  const TetMesh3 direct1 = extract_interval_volume_3d(s.grid(), s.values(1), 0.1, 0.9, test::cube3_table());
  EXPECT_NEAR(total_volume3(b.volume_start), total_volume3(direct0), kTol);
  EXPECT_NEAR(total_volume3(b.volume_end), total_volume3(direct1), kTol);
  EXPECT_EQ(b.volume_start.tets.size(), direct0.tets.size());
  expect_conforming(b.volume_start);
  // Interpolation inverts a few tets (DESIGN.md section 1); the same ones as in the 3D table's
  // own triangulation, since it is the same triangulation.
  auto inverted = [](const TetMesh3& m) {
    int n = 0;
    for (const auto& t : m.tets)
      n += tet_volume3(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0;
    return n;
  };
  EXPECT_EQ(inverted(b.volume_start), inverted(direct0));
}

TEST(ExtractIo, Tv4RoundTripsAndRejectsDamage) {
  const auto s = series_of(box(5), {0.0, 1.0}, smooth);
  const auto m = extract(s, 0.1, 0.9);
  test::TempDir dir;
  write_simplex_mesh(dir / "v.tv4", m);
  EXPECT_TRUE(identical(read_simplex_mesh(dir / "v.tv4"), m));
  const std::string bytes = test::read_text(dir / "v.tv4");
  test::write_text(dir / "short.tv4", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(read_simplex_mesh(dir / "short.tv4"), InputError);
  std::string flipped = bytes;
  flipped[100] ^= 1;
  test::write_text(dir / "flip.tv4", flipped);
  EXPECT_THROW(read_simplex_mesh(dir / "flip.tv4"), InputError);
  test::write_text(dir / "bad.tv4", "not a volume");
  EXPECT_THROW(read_simplex_mesh(dir / "bad.tv4"), InputError);
  EXPECT_THROW(read_simplex_mesh(dir / "missing.tv4"), InputError);
  // A writer to a missing folder fails cleanly and leaves nothing.
  EXPECT_THROW(write_simplex_mesh(dir / "no" / "v.tv4", m), InputError);
}

TEST(ExtractIo, VtuFilesCarryPointsCellsAndArrays) {
  const auto s = series_of(box(5), {0.0, 1.0}, smooth);
  const auto m = extract(s, 0.1, 0.9);
  const TetMesh3 slice = slice_at_time(m, 0.25, 0.0, 1.0);
  test::TempDir dir;
  write_vtu(dir / "slice.vtu", slice);
  const std::string text = test::read_text(dir / "slice.vtu");
  EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(slice.points.size()) + "\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfCells=\"" + std::to_string(slice.tets.size()) + "\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"t\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"f\""), std::string::npos);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}

}  // namespace
}  // namespace tviv
