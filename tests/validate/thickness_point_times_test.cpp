// check_point_times (thickness.hpp): the projected input points carry their 4D point's time,
// bit for bit. Passes on a projection, fails on a changed, NaN or missing time, naming the
// point with the largest difference.
#include <gtest/gtest.h>

#include <cmath>

#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/validate/thickness.hpp"
#include "volume_fixtures.hpp"

namespace tviv {
namespace {

struct Projected {
  SimplexMesh4 mesh;
  ThickTetMesh tets;
};

Projected projected() {
  const TimeSeries s = test::series_of(test::box(5), {0.0, 0.4, 1.0}, [](const Vec3& p, double t) {
    return std::sin(4 * p[0] + 2 * t) + p[1] * p[2];
  });
  ExtractOptions o;
  o.alpha = 0.1;
  o.beta = 0.8;
  Projected r;
  r.mesh = extract_interval_volume(s, ExtractTables{&test::cube4_table(), nullptr}, o);
  ProjectOptions po;
  po.spatial_node_count = static_cast<std::uint64_t>(node_count(s.grid()));
  r.tets = project_simplices<FilteredExactKernel>(r.mesh, po);
  return r;
}

TEST(ThicknessPointTimes, PassesOnAProjection) {
  const Projected p = projected();
  ASSERT_GT(p.mesh.points.size(), 100u);
  const ThicknessReport r = check_point_times(p.mesh, p.tets);
  EXPECT_TRUE(r.passed) << r.summary();
  EXPECT_EQ(r.checked, p.mesh.points.size());
  EXPECT_EQ(r.worst_index, -1);
}

TEST(ThicknessPointTimes, FailsOnAChangedTimeNamingTheLargestDifference) {
  Projected p = projected();
  p.tets.t[7] = std::nextafter(p.tets.t[7], 10.0);  // one unit of rounding
  p.tets.t[40] += 0.25;
  const ThicknessReport r = check_point_times(p.mesh, p.tets);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failures, 2u);
  EXPECT_EQ(r.worst_index, 40) << r.summary();
  EXPECT_EQ(r.worst_kind, "point");
  EXPECT_NEAR(r.worst_value, 0.25, 1e-12);  // |difference|; 1e-12: t is at most 1 here
}

TEST(ThicknessPointTimes, FailsOnANaNOrAMissingTime) {
  Projected p = projected();
  p.tets.t[3] += 0.5;
  p.tets.t[11] = std::nan("");
  const ThicknessReport r = check_point_times(p.mesh, p.tets);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.worst_index, 11) << r.summary();  // NaN is worse than any number
  p = projected();
  p.tets.t.resize(p.mesh.points.size() - 1);
  const ThicknessReport short_one = check_point_times(p.mesh, p.tets);
  EXPECT_FALSE(short_one.passed);
  EXPECT_NE(short_one.worst.find("point times for"), std::string::npos) << short_one.summary();
}

}  // namespace
}  // namespace tviv
