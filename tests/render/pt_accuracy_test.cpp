// The projected-tetrahedra renderer against the constant plate (analytic) and the CPU reference
// integrator (independent ray / tetrahedron clipping in double precision).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "render_fixtures.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

using test::camera_for;
using test::volume_list;

GlRenderer& renderer(int size) {
  // One OSMesa context per test binary (0.2 s warm-up), deliberately never destroyed: Mesa's exit
  // handlers are registered after this static and run before its destructor would, and
  // destroying a context after them can crash at exit.
  static GlRenderer* r = new GlRenderer(size, size);
  r->resize(size, size);
  return *r;
}

// Plate interior in the image: the pixels whose rays cross the plate's top and bottom faces only.
// The plate spans [0,8]^2 x [0,2]; the view direction (0.31, 0.23, -1) shifts the bottom face by
// (0.62, 0.46) relative to the top, so points of the top face inside [1.2, 6.8]^2 are interior.
struct Rect { int x0, y0, x1, y1; };
Rect interior_pixels(const Camera& cam) {
  const glm::dmat4 vp = cam.view_proj();
  double lo_x = 1e9, lo_y = 1e9, hi_x = -1e9, hi_y = -1e9;
  for (double x : {1.2, 6.8})
    for (double y : {1.2, 6.8}) {
      const glm::dvec4 c = vp * glm::dvec4(x, y, 2.0, 1.0);
      const double wx = (c.x / c.w * 0.5 + 0.5) * cam.width;
      const double wy = cam.height - (c.y / c.w * 0.5 + 0.5) * cam.height;
      lo_x = std::min(lo_x, wx), hi_x = std::max(hi_x, wx);
      lo_y = std::min(lo_y, wy), hi_y = std::max(hi_y, wy);
    }
  // The projected square is a slightly rotated quadrilateral: keep its inner third.
  const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
  const double hx = (hi_x - lo_x) / 3, hy = (hi_y - lo_y) / 3;
  return {int(cx - hx), int(cy - hy), int(cx + hx), int(cy + hy)};
}

TEST(PtRenderer, ReportsCoreProfileContext) {
  GlRenderer& r = renderer(64);
  std::printf("GL_VERSION %s\nGL_RENDERER %s\nGLSL %s\n", r.info().version.c_str(),
              r.info().renderer.c_str(), r.info().glsl.c_str());
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(r.info().version.c_str(), "%d.%d", &major, &minor), 2);
  EXPECT_GE(major * 10 + minor, 43);  // the ray variant needs shader storage buffers (4.3)
}

TEST(ConstantPlate, UniformWithDtAndPatternedWithout) {
  const ThickTetMesh plate = test::constant_plate();
  for (PtClassification where : {PtClassification::cpu, PtClassification::geometry_shader})
  for (Projection proj : {Projection::orthographic, Projection::perspective}) {
    SCOPED_TRACE(to_string(where));
    auto volume_list = [&](const ThickTetMesh& m, double tau, PtVariant v) {
      DrawList l = test::volume_list(m, tau, v);
      l.classification = where;
      return l;
    };
    const DrawList exact = volume_list(plate, 0.25, PtVariant::exact);
    const Camera cam = camera_for(exact, proj, 256);
    const Rect in = interior_pixels(cam);
    ASSERT_GT(in.x1 - in.x0, 40);
    const ImageF with_dt = renderer(256).render(exact, cam);
    const ImageF plain =
        renderer(256).render(volume_list(plate, 0.25, PtVariant::plain), cam);
    const ImageF cheap = renderer(256).render(volume_list(plate, 0.25, PtVariant::cheap), cam);
    const double rsd_exact = relative_std_dev(with_dt, 3, in.x0, in.y0, in.x1, in.y1);
    const double rsd_plain = relative_std_dev(plain, 3, in.x0, in.y0, in.x1, in.y1);
    const double rsd_cheap = relative_std_dev(cheap, 3, in.x0, in.y0, in.x1, in.y1);
    std::printf("%s %s plate relative std dev: exact %.3g, cheap %.3g, plain (Table 1) %.3g\n",
                to_string(where), proj == Projection::orthographic ? "ortho" : "persp", rsd_exact, rsd_cheap,
                rsd_plain);
    if (proj == Projection::orthographic) {
      EXPECT_LT(rsd_exact, 1e-3);
      // Orthographic depth through a plate of thickness 2 along a unit ray: tau * 2 / cos.
      const double expected = 0.25 * 2.0 * glm::length(glm::dvec3(0.31, 0.23, -1.0));
      EXPECT_NEAR(with_dt.pixel((in.x0 + in.x1) / 2, (in.y0 + in.y1) / 2)[3], expected,
                  1e-4);  // float accumulation of ~100 fragments
      EXPECT_GT(rsd_plain, 0.01) << "the Table 1 pattern must show";
      EXPECT_GT(rsd_plain, 100 * rsd_exact);
    } else {
      // Perspective rays cross the plate at varying angles, so the depth itself varies; divide
      // by the reference image (which integrates the true model) to see the pattern or its
      // absence.
      const ImageF ref = render_reference(exact, cam);
      auto ratio = [&](const ImageF& img) {
        ImageF r(img.width, img.height);
        for (std::size_t p = 0; p < img.pixel_count(); ++p)
          r.data[p * 4 + 3] = ref.data[p * 4 + 3] > 0 ? img.data[p * 4 + 3] / ref.data[p * 4 + 3] : 0;
        return r;
      };
      const double rr_exact = relative_std_dev(ratio(with_dt), 3, in.x0, in.y0, in.x1, in.y1);
      const double rr_plain = relative_std_dev(ratio(plain), 3, in.x0, in.y0, in.x1, in.y1);
      std::printf("persp plate / reference relative std dev: exact %.3g, plain %.3g\n", rr_exact,
                  rr_plain);
      EXPECT_LT(rr_exact, 1e-3);
      EXPECT_GT(rr_plain, 0.01) << "the Table 1 pattern must show";
    }
  }
}

struct Case {
  const char* name;
  Projection projection;
  int scene;  // 0 plate, 1 moving block, 2 random tets
};

class ExactVsReference : public ::testing::TestWithParam<Case> {};

TEST_P(ExactVsReference, MaxAbsErrorAtMost1e3) {
  const Case c = GetParam();
  const ThickTetMesh mesh = c.scene == 0   ? test::constant_plate()
                            : c.scene == 1 ? test::moving_block()
                                           : synthetic::random_thick_tets(400, 7, 0.3);
  const double tau = c.scene == 2 ? 0.8 : 0.3;
  const Camera cam = camera_for(volume_list(mesh, tau, PtVariant::exact), c.projection, 192);
  const ImageF ref = render_reference(volume_list(mesh, tau, PtVariant::exact), cam);
  for (PtClassification where : {PtClassification::cpu, PtClassification::geometry_shader})
    for (PtVariant v : {PtVariant::exact, PtVariant::cheap, PtVariant::plain, PtVariant::ray}) {
      DrawList list = volume_list(mesh, tau, v);
      list.classification = where;
      const ImageF pt = renderer(192).render(list, cam);
      const ImageMetrics depth = compare_images(pt, ref, 3);
      const ImageMetrics opacity = compare_images(tone_map(pt), tone_map(ref), 3);
      const ImageMetrics colour = compare_images(tone_map(pt), tone_map(ref), -1);
      std::printf("%-22s %-3s %-5s depth max %.3g rmse %.3g | opacity max %.3g psnr %.1f dB | "
                  "colour max %.3g\n",
                  c.name, where == PtClassification::cpu ? "cpu" : "gs", to_string(v),
                  depth.max_abs, depth.rmse, opacity.max_abs, opacity.psnr_db, colour.max_abs);
      if (v == PtVariant::exact || v == PtVariant::ray) {
        EXPECT_LE(opacity.max_abs, 1e-3)
            << to_string(where) << " " << to_string(v) << " worst pixel " << opacity.worst_x
            << "," << opacity.worst_y;
        EXPECT_LE(colour.max_abs, 1e-3) << to_string(where) << " " << to_string(v);
      } else {
        // The baselines are approximations: they must differ visibly (else the comparison could
        // not tell the variants apart).
        EXPECT_GT(opacity.max_abs, 1e-2) << to_string(where) << " " << to_string(v);
      }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, ExactVsReference,
    ::testing::Values(Case{"plate_ortho", Projection::orthographic, 0},
                      Case{"plate_persp", Projection::perspective, 0},
                      Case{"moving_block_ortho", Projection::orthographic, 1},
                      Case{"moving_block_persp", Projection::perspective, 1},
                      Case{"random_ortho", Projection::orthographic, 2},
                      Case{"random_persp", Projection::perspective, 2}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace tviv::render
