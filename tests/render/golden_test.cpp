// Small golden images. Their independent reason to be right: they are written by the CPU
// reference integrator (double precision ray / tetrahedron clipping, not the OpenGL renderer),
// and the constant plate's value is checked analytically before it is written. The PT renderer
// must match them within the 8-bit quantisation (0.5/255) plus its accuracy bound (1e-3).
// Regenerate with TVIV_WRITE_GOLDEN=1 (writes into the source tree's tests/render/golden).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "render_fixtures.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

std::filesystem::path golden_dir() {
  // Beside this source file (TVIV_SOURCE_DIR is not always passed by ctest).
  return std::filesystem::path(__FILE__).parent_path() / "golden";
}

struct Golden {
  const char* name;
  int scene;  // 0 plate, 1 moving block
  Projection projection;
  Compositing compositing;
};

class GoldenImage : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenImage, PtMatchesReferenceGolden) {
  const Golden g = GetParam();
  const ThickTetMesh mesh = g.scene == 0 ? test::constant_plate() : test::moving_block();
  const DrawList list = test::volume_list(mesh, 0.3, PtVariant::exact, g.compositing);
  const Camera cam = test::camera_for(list, g.projection, 64);
  const std::filesystem::path file = golden_dir() / (std::string(g.name) + ".png");
  if (std::getenv("TVIV_WRITE_GOLDEN")) {
    const ImageF ref = tone_map(render_reference(list, cam));
    if (g.scene == 0 && g.projection == Projection::orthographic &&
        g.compositing == Compositing::additive) {
      // Analytic check before writing: the plate's centre pixel is 1 - exp(-tau 2 |d| / |d_z|)
      // in the alpha channel (red and green split it by the colour at the dt-weighted t).
      const double depth = 0.3 * 2.0 * glm::length(glm::dvec3(0.31, 0.23, -1.0));
      ASSERT_NEAR(ref.pixel(32, 32)[3], 1.0 - std::exp(-depth), 1e-6);
    }
    std::filesystem::create_directories(golden_dir());
    write_png(file, ref, 16);
  }
  ASSERT_TRUE(std::filesystem::exists(file)) << file << " missing (TVIV_WRITE_GOLDEN=1 makes it)";
  const ImageF golden = read_png(file);
  GlRenderer renderer(64, 64);
  // Both exact variants: the paper's PT and the ray variant (the reference ignores the variant).
  for (PtVariant v : {PtVariant::exact, PtVariant::ray}) {
    DrawList drawn = list;
    drawn.variant = v;
    const ImageF pt = tone_map(renderer.render(drawn, cam));
    // 16-bit golden: quantisation 0.5/65535; PT accuracy 1e-3 (see pt_accuracy_test).
    const double tolerance = 1e-3 + 0.5 / 65535;
    for (int c = 0; c < 3; ++c)
      EXPECT_LE(compare_images(pt, golden, c).max_abs, tolerance) << to_string(v) << " channel " << c;
  }
  // And the image is not blank: the golden test must be able to fail.
  double sum = 0;
  for (std::size_t p = 0; p < golden.pixel_count(); ++p) sum += golden.data[p * 4 + 1];
  EXPECT_GT(sum, 10.0);
}

INSTANTIATE_TEST_SUITE_P(
    Small, GoldenImage,
    ::testing::Values(Golden{"plate_ortho", 0, Projection::orthographic, Compositing::additive},
                      Golden{"block_ortho", 1, Projection::orthographic, Compositing::additive},
                      Golden{"block_persp", 1, Projection::perspective, Compositing::additive},
                      Golden{"block_max", 1, Projection::orthographic, Compositing::maximum}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace tviv::render
