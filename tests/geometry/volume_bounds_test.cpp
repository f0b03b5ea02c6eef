// The interval volume's box from the node values alone (geometry/volume_bounds.hpp, what frame
// "volume" of a streamed render uses) is the box of the extracted and projected tetrahedra, on
// regular and curvilinear grids, along t and along a tilted direction. (A tetrahedral case, a
// Kuhn-split box, passed too when written, 2026-12-22, but costs 3.2 s here, nearly all of it
// generating the prism table, over the 3 s a test may take.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/volume_bounds.hpp"

namespace tviv {
namespace {

struct Case {
  const char* name;
  const char* field;
  double alpha, beta;
  int steps;
};

class VolumeBounds : public ::testing::TestWithParam<Case> {};

TEST_P(VolumeBounds, IsTheBoxOfTheProjectedTetrahedra) {
  const Case c = GetParam();
  SyntheticOptions o;
  o.steps = c.steps;
  if (std::string(c.field) == "blobs") o.dims = {12, 12, 12};
  const TimeSeries series = make_synthetic_series(c.field, o);
  const SimplexMesh4 volume = extract_series(series, c.alpha, c.beta);
  ASSERT_GT(volume.simplices.size(), 100u);
  for (const std::array<double, 4> direction : {std::array<double, 4>{0, 0, 0, 1},
                                                 std::array<double, 4>{0.3, -0.2, 0.1, 1}}) {
    SCOPED_TRACE(direction[0]);
    const ProjectionFrame frame = make_projection_frame(direction);
    const ThickTetMesh tets = project_simplices(volume, projection_options(series.grid(), direction),
                                                ProjectionKernel::filtered);
    VolumeBox expected;
    for (const auto& p : world_points(tets)) expected.add(p);
    const VolumeBox box = interval_volume_box(series, c.alpha, c.beta, frame);
    ASSERT_FALSE(box.empty());
    // Along t the same points, computed the same way: equal. Along a tilted direction the
    // projected tetrahedra's extreme points are the same projected vertices (their interior
    // points, Radon points and edge crossings, lie inside): equal to the rounding of the
    // projection and of adding the origin, a few units of the coordinates' last place.
    const double slack = frame.along_t() ? 0.0 : 1e-12 * (1 + std::abs(expected.hi[0] - expected.lo[0]));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(box.lo[k], expected.lo[k], slack) << "axis " << k;
      EXPECT_NEAR(box.hi[k], expected.hi[k], slack) << "axis " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Grids, VolumeBounds,
                         ::testing::Values(Case{"regular", "blobs", 20, 40, 3},
                                           Case{"ramp", "ramp", 8, 12, 2},
                                           Case{"curvilinear", "tapered-cylinder", 0.7, 0.9, 3}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(VolumeBounds, EmptyIntervalGivesAnEmptyBox) {
  const TimeSeries series = make_synthetic_series("ramp");
  EXPECT_TRUE(interval_volume_box(series, 1000, 2000, make_projection_frame({0, 0, 0, 1})).empty());
}

}  // namespace
}  // namespace tviv
