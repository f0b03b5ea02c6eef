// The auto extinction rule: the chosen percentile of the covered pixels reaches the target
// opacity (checked on a full-size reference image, not the estimate), tau scales inversely with
// dt, and an empty view gives 0 (the caller's fallback).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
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

class AutoTauRules : public ::testing::TestWithParam<AutoTauRule> {};

TEST_P(AutoTauRules, MedianCoveredPixelReachesTheTargetOpacity) {
  const ThickTetMesh block = test::moving_block();
  const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                      Projection::orthographic, 256);
  for (double target : {0.5, 0.85}) {
    AutoTauOptions o;
    o.rule = GetParam();
    o.target_opacity = target;
    const double tau = auto_tau(block, cam, o);
    ASSERT_GT(tau, 0);
    // The estimate is a 96 x 96 image of the same view: its median differs from the full
    // image's by the sampling of the silhouette edges, a few percent of the opacity here.
    EXPECT_NEAR(median_covered_opacity(block, tau, cam), target, 0.05) << "target " << target;
  }
}

TEST_P(AutoTauRules, ScalesInverselyWithDt) {
  ThickTetMesh block = test::moving_block();
  const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                      Projection::orthographic, 128);
  AutoTauOptions o;
  o.rule = GetParam();
  const double tau1 = auto_tau(block, cam, o);
  for (double& d : block.dt) d *= 4;  // a power of two: every depth scales exactly
  const double tau4 = auto_tau(block, cam, o);
  EXPECT_DOUBLE_EQ(tau1, 4 * tau4);
}

TEST_P(AutoTauRules, NothingInViewGivesZero) {
  const ThickTetMesh block = test::moving_block();
  Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                Projection::orthographic, 64);
  cam.target += glm::dvec3(1000, 0, 0);  // look far away from the block
  cam.eye += glm::dvec3(1000, 0, 0);
  AutoTauOptions o;
  o.rule = GetParam();
  EXPECT_EQ(auto_tau(block, cam, o), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Rules, AutoTauRules,
                         ::testing::Values(AutoTauRule::splat, AutoTauRule::reference),
                         [](const auto& info) {
                           return std::string(info.param == AutoTauRule::splat ? "splat" : "reference");
                         });

// Issue 14: the splat rule (no ray casting) chooses within 10 % of the reference rule's tau, with
// and without dt, orthographic and perspective. A wrong mass (say the volume without the 1/6,
// or dt ignored) is off by far more than 10 %: the bound can fail.
TEST(AutoTau, SplatRuleIsWithinTenPercentOfTheReferenceRule) {
  const ThickTetMesh block = test::moving_block();
  for (Projection projection : {Projection::orthographic, Projection::perspective})
    for (bool ignore_dt : {false, true}) {
      const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact),
                                          projection, 256);
      AutoTauOptions splat, reference;
      splat.ignore_dt = reference.ignore_dt = ignore_dt;
      reference.rule = AutoTauRule::reference;
      const double a = auto_tau(block, cam, splat), b = auto_tau(block, cam, reference);
      ASSERT_GT(b, 0);
      EXPECT_NEAR(a / b, 1.0, 0.10) << (projection == Projection::orthographic ? "ortho" : "persp")
                                    << (ignore_dt ? ", dt ignored" : "") << ": splat " << a
                                    << ", reference " << b;
    }
}

// The image rule on a frame of known depths: covered pixels (D > 0) 1..5, the rest empty, so the
// median covered depth is 3 and tau = -ln(1 - 0.85) / 3; the colour channels are ignored. An
// image with nothing covered gives 0.
TEST(AutoTau, ImageRuleTakesTheMedianCoveredPixelOfTheFrame) {
  ImageF frame;
  frame.width = 4, frame.height = 2;
  frame.data.assign(4 * 8, 0.0f);
  const float depths[8] = {0, 5, 0, 1, 4, 0, 2, 3};
  for (int p = 0; p < 8; ++p) frame.data[p * 4 + 3] = depths[p], frame.data[p * 4] = 100.0f;
  AutoTauOptions o;
  o.rule = AutoTauRule::image;
  EXPECT_DOUBLE_EQ(tau_from_depth_image(frame, o), -std::log(1.0 - 0.85) / 3.0);
  o.target_opacity = 0.5;
  EXPECT_DOUBLE_EQ(tau_from_depth_image(frame, o), std::log(2.0) / 3.0);
  for (int p = 0; p < 8; ++p) frame.data[p * 4 + 3] = 0;
  EXPECT_EQ(tau_from_depth_image(frame, o), 0.0);
  EXPECT_THROW(AutoTauEstimate(Camera{}, o), std::invalid_argument);  // not an estimate
}

// Issue 14: the image rule (the frame drawn at tau 1 is its own estimate, at full resolution)
// reaches the target on the full-size reference image and chooses within 10 % of the reference
// rule's tau. The frame here is the reference integrator's; the PT renderer's frame is the same
// image to the renderer's accuracy (pt_accuracy_test).
TEST(AutoTau, ImageRuleIsWithinTenPercentOfTheReferenceRule) {
  const ThickTetMesh block = test::moving_block();
  for (Projection projection : {Projection::orthographic, Projection::perspective}) {
    const Camera cam = test::camera_for(test::volume_list(block, 1.0, PtVariant::exact), projection, 256);
    const ImageF frame = render_reference(test::volume_list(block, 1.0, PtVariant::exact), cam);
    AutoTauOptions image, reference;
    image.rule = AutoTauRule::image;
    reference.rule = AutoTauRule::reference;
    const double a = tau_from_depth_image(frame, image), b = auto_tau(block, cam, reference);
    ASSERT_GT(b, 0);
    EXPECT_NEAR(a / b, 1.0, 0.10) << "image " << a << ", reference " << b;
    // Exact at full resolution: the median covered pixel of the frame drawn at that tau reaches
    // 0.85 (the same middle pixel is chosen; 0.01 leaves room for the frame at tau being the
    // frame at 1 times tau only to the integrator's rounding, about 1e-4 relative).
    EXPECT_NEAR(median_covered_opacity(block, a, cam), 0.85, 0.01);
  }
}

}  // namespace
}  // namespace tviv::render
