// Positions relative to the grid's origin (meshes.hpp, issue 13 item 9): the same small series
// on a grid at (0, 0, 0) and at (2^30, 2^30, 0) gives the thickness validators the same
// rounding-level errors, and what is written to files is in world coordinates.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"
#include "tviv/core/io.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/extract_io.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/geometry/slice.hpp"
#include "tviv/validate/external_volume.hpp"
#include "tviv/validate/thickness.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

constexpr double kFar = 0x1p30;  // a double's unit of rounding there is 2^-22
constexpr double kAlpha = 1.5, kBeta = 9.0;

// 8^3 nodes with unit spacing (cells of size 1, as the viscous fingers' grid) at `origin`, three
// steps. The field is a function of the node's offset from the origin (exact here: integers
// below 2^53), so both placements carry the same values, and the curved alpha surface meets many
// table entries while a plate of cells stays fully inside.
TimeSeries series_at(const Vec3& origin) {
  RegularGrid g = test::box(8, 7.0);
  g.origin = origin;
  return test::series_of(Grid{g}, {0.0, 0.5, 1.0}, [&](const Vec3& p, double t) {
    const double x = p[0] - origin[0], y = p[1] - origin[1], z = p[2] - origin[2];
    return (x - 3.3) * (x - 3.3) / 4 + (y - 3.6) * (y - 3.6) / 3 + 0.5 * z + 2 * t;
  });
}

struct Pipeline {
  TimeSeries series;
  SimplexMesh4 mesh;
  ThickTetMesh tets;
  ThicknessReport volumes, constant;
};

Pipeline run_at(const Vec3& origin) {
  Pipeline r{series_at(origin), {}, {}, {}, {}};
  ExtractOptions eo;
  eo.alpha = kAlpha;
  eo.beta = kBeta;
  r.mesh = extract_interval_volume(r.series, ExtractTables{&test::cube4_table(), nullptr}, eo);
  ProjectOptions po;
  po.spatial_node_count = static_cast<std::uint64_t>(node_count(r.series.grid()));
  r.tets = project_simplices(r.mesh, po);
  r.volumes = check_simplex_volumes(r.mesh, r.tets, make_projection_frame(po.direction));
  const auto cells = fully_inside_cells(r.series, kAlpha, kBeta);
  EXPECT_GT(cells.size(), 20u);
  r.constant = check_constant_thickness(r.mesh, r.tets, cells, 16);
  return r;
}

// Rounding level for these errors: simplex-volume compares a sum of a few tetrahedra's
// volume x mean dt with a 4-volume of at most 0.5 (unit cells, steps 0.5 apart), constant-
// thickness a sum of a few interpolated dt with 0.5; each is a few dozen operations on numbers of
// size ~1, so errors of ~1e-15. 1e-13 leaves a factor of 100 and is far below what absolute
// positions at 2^30 give (~1e-7 here; 1.9e-5 and 6.5e-8 on the viscous fingers).
constexpr double kRoundingLevel = 1e-13;

TEST(RelativePositions, ValidatorErrorsStayAtRoundingLevelFarFromTheOrigin) {
  const Pipeline near = run_at({0, 0, 0});
  const Pipeline far = run_at({kFar, kFar, 0});
  ASSERT_GT(near.mesh.simplices.size(), 1000u);
  ASSERT_EQ(far.mesh.simplices.size(), near.mesh.simplices.size());
  for (const Pipeline* r : {&near, &far}) {
    SCOPED_TRACE(r == &near ? "at (0, 0, 0)" : "at (2^30, 2^30, 0)");
    EXPECT_TRUE(r->volumes.passed) << r->volumes.worst;
    EXPECT_TRUE(r->constant.passed) << r->constant.worst;
    EXPECT_GT(r->volumes.checked, 1000u);
    EXPECT_GT(r->constant.checked, 20u);
    EXPECT_LT(r->volumes.worst_value, kRoundingLevel);
    EXPECT_LT(r->constant.worst_value, kRoundingLevel);
  }
  // On a regular grid the stored positions are index x spacing wherever the grid lies, so the
  // two runs are the same computation.
  EXPECT_EQ(far.volumes.worst_value, near.volumes.worst_value);
  EXPECT_EQ(far.constant.worst_value, near.constant.worst_value);
  EXPECT_EQ(far.volumes.max_relative_error, near.volumes.max_relative_error);
  EXPECT_EQ(far.constant.max_relative_error, near.constant.max_relative_error);
}

TEST(RelativePositions, MeshesCarryTheGridsOriginThroughSlicesAndProjection) {
  const Pipeline far = run_at({kFar, kFar, 0});
  EXPECT_EQ(far.mesh.origin, (MeshOrigin{kFar, kFar, 0}));
  EXPECT_EQ(far.tets.origin, far.mesh.origin);  // along t the projection keeps (x, y, z)
  EXPECT_EQ(slice_at_time(far.mesh, 0.25, 0.0, 1.0).origin, far.mesh.origin);
  // The points are relative: inside the grid's extent [0, 7], not near 2^30.
  for (const auto& p : far.mesh.points)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(p[c] >= 0 && p[c] <= 7) << p[c];
  // A node vertex's world position is the grid's node, exactly.
  std::size_t nodes = 0;
  for (std::size_t v = 0; v < far.mesh.points.size(); ++v) {
    if (!far.mesh.keys[v].is_node()) continue;
    const auto n = static_cast<std::int64_t>(far.mesh.keys[v].a %
                                             static_cast<std::uint64_t>(node_count(far.series.grid())));
    ASSERT_EQ(world_position(far.mesh.origin, far.mesh.points[v]), node_position(far.series.grid(), n));
    ++nodes;
  }
  EXPECT_GT(nodes, 100u);
}

TEST(RelativePositions, WrittenFilesCarryWorldCoordinates) {
  test::TempDir dir;
  const Pipeline far = run_at({kFar, kFar, 0});
  const TetMesh3 slice = slice_at_time(far.mesh, 0.25, 0.0, 1.0);
  ASSERT_GT(slice.points.size(), 100u);
  write_vtu(dir / "slice.vtu", slice);
  const Dataset back = read_dataset((dir / "slice.vtu").string());
  const auto* tets = std::get_if<TetrahedralGrid>(&back.grid);
  ASSERT_NE(tets, nullptr);
  ASSERT_EQ(tets->points.size(), slice.points.size());
  const auto box = grid_bounds(far.series.grid());
  for (std::size_t i = 0; i < slice.points.size(); ++i) {
    ASSERT_EQ(tets->points[i], world_position(slice.origin, slice.points[i])) << "point " << i;
    for (int c = 0; c < 3; ++c)
      ASSERT_TRUE(tets->points[i][c] >= box[0][c] && tets->points[i][c] <= box[1][c]);
  }
  // The .tv4 keeps the relative points and the origin, and reads back identically.
  write_simplex_mesh(dir / "far.tv4", far.mesh);
  const SimplexMesh4 again = read_simplex_mesh(dir / "far.tv4");
  EXPECT_EQ(again.origin, far.mesh.origin);
  EXPECT_TRUE(identical(again, far.mesh));
  // So does the streamed form, piece by piece.
  {
    SimplexMeshStreamWriter writer(dir / "streamed.tv4");
    ExtractOptions eo;
    eo.alpha = kAlpha;
    eo.beta = kBeta;
    extract_interval_volume_streaming(far.series, ExtractTables{&test::cube4_table(), nullptr}, eo,
                                      [&](const ExtractedPiece& p) { writer.append(p.mesh); });
    writer.finish();
  }
  EXPECT_TRUE(identical(read_simplex_mesh(dir / "streamed.tv4"), far.mesh));
}

// What a version 1 or 2 .tv4 of the far grid holds: absolute points (origin 0), each computed
// as extraction computed it before meshes had an origin (a + s (b - a) at world coordinates).
SimplexMesh4 absolute_as_before(const SimplexMesh4& m, const TimeSeries& series) {
  SimplexMesh4 out = m;
  out.origin = {0, 0, 0};
  const auto nodes = static_cast<std::uint64_t>(node_count(series.grid()));
  auto at = [&](std::uint64_t id, double& f) {
    const auto n = static_cast<std::int64_t>(id % nodes);
    const std::size_t k = id / nodes;
    f = series.values(k)[static_cast<std::size_t>(n)];
    const Vec3 x = node_position(series.grid(), n);
    return std::array<double, 4>{x[0], x[1], x[2], series.time(k)};
  };
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    const VertexKey& key = m.keys[v];
    double fa = 0, fb = 0;
    const auto a = at(key.a, fa), b = at(key.b, fb);
    const double s = key.is_node() ? 0.0 : edge_parameter(fa, fb, key.level ? kBeta : kAlpha);
    for (int c = 0; c < 4; ++c) out.points[v][c] = a[c] == b[c] ? a[c] : a[c] + s * (b[c] - a[c]);
  }
  return out;
}

TEST(RelativePositions, AnOlderAbsoluteVolumeOfTheFarGridStillPasses) {
  const Pipeline far = run_at({kFar, kFar, 0});
  const SimplexMesh4 old = absolute_as_before(far.mesh, far.series);
  ExternalVolumeOptions o;
  o.source = "old.tv4";
  o.table = &test::cube4_table();
  const ConsistencyReport r = validate_external_volume4(old, far.series, kAlpha, kBeta, o);
  for (const auto& c : r.checks) EXPECT_TRUE(c.passed) << c.name << ": " << c.worst;
  EXPECT_TRUE(r.passed());
}

TEST(RelativePositions, CurvilinearGridsAreTranslatedExactly) {
  // A curvilinear grid far from (0, 0, 0) on x only: its origin is the box's minimum on x and 0
  // on y (the box reaches 0 there), and every node's offset is exact (Sterbenz).
  CurvilinearGrid cg;
  cg.dims = {3, 2, 2};
  for (std::int64_t k = 0; k < 2; ++k)
    for (std::int64_t j = 0; j < 2; ++j)
      for (std::int64_t i = 0; i < 3; ++i)
        cg.points.push_back({kFar + 0.25 * double(i) + 0x1p-20 * double(j), double(j) - 0.5,
                             double(k) + 3.0});
  const Grid g{cg};
  EXPECT_EQ(position_origin(g), (Vec3{kFar, 0.0, 3.0}));
  for (std::int64_t n = 0; n < node_count(g); ++n) {
    const Vec3 p = node_position(g, n), r = relative_node_position(g, n, position_origin(g));
    EXPECT_EQ(world_position(position_origin(g), r), p);
  }
  // A regular grid: its own origin, and index x spacing without the absolute rounding.
  RegularGrid rg = test::box(3, 2.0);
  rg.origin = {kFar, 0.1, -7};
  EXPECT_EQ(position_origin(Grid{rg}), rg.origin);
  EXPECT_EQ(relative_node_position(Grid{rg}, 26, rg.origin), (Vec3{2.0, 2.0, 2.0}));
}

}  // namespace
}  // namespace tviv
