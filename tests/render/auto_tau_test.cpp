// The auto extinction rule: the chosen percentile of the covered pixels reaches the target
// opacity (checked on a full-size reference image, not the estimate), tau scales inversely with
// dt, and an empty view gives 0 (the caller's fallback).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render_fixtures.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

double median_covered_opacity(const ThickTetMesh& mesh, double tau, const Camera& cam) {
  const ImageF depth = render_reference(test::volume_list(mesh, tau, PtVariant::exact), cam);
  std::vector<double> covered;
  for (std::size_t p = 0; p < depth.pixel_count(); ++p)
    if (depth.data[p * 4 + 3] > 0) covered.push_back(1.0 - std::exp(-double(depth.data[p * 4 + 3])));
  EXPECT_FALSE(covered.empty());
  std::nth_element(covered.begin(), covered.begin() + covered.size() / 2, covered.end());
  return covered[covered.size() / 2];
}

TEST(AutoTau, MedianCoveredPixelReachesTheTargetOpacity) {
  const ThickTetMesh block = test::moving_block();
  const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                      Projection::orthographic, 256);
  for (double target : {0.5, 0.85}) {
    AutoTauOptions o;
    o.target_opacity = target;
    const double tau = auto_tau(block, cam, o);
    ASSERT_GT(tau, 0);
    // The estimate is a 96 x 96 image of the same view: its median differs from the full
    // image's by the sampling of the silhouette edges, a few percent of the opacity here.
    EXPECT_NEAR(median_covered_opacity(block, tau, cam), target, 0.05) << "target " << target;
  }
}

TEST(AutoTau, ScalesInverselyWithDt) {
  ThickTetMesh block = test::moving_block();
  const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                      Projection::orthographic, 128);
  const double tau1 = auto_tau(block, cam);
  for (double& d : block.dt) d *= 4;  // a power of two: every depth scales exactly
  const double tau4 = auto_tau(block, cam);
  EXPECT_DOUBLE_EQ(tau1, 4 * tau4);
}

TEST(AutoTau, NothingInViewGivesZero) {
  const ThickTetMesh block = test::moving_block();
  Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                Projection::orthographic, 64);
  cam.target += glm::dvec3(1000, 0, 0);  // look far away from the block
  cam.eye += glm::dvec3(1000, 0, 0);
  EXPECT_EQ(auto_tau(block, cam), 0.0);
}

}  // namespace
}  // namespace tviv::render
