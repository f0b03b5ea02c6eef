// The projected-tetrahedra renderer against the constant plate (analytic) and the CPU reference
// integrator (independent ray / tetrahedron clipping in double precision).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <tbb/global_control.h>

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

// The ray variant's two covering-triangle paths: from the geometry shader and from the CPU.
constexpr PtClassification kCoveringPaths[] = {PtClassification::geometry_shader,
                                               PtClassification::cpu_covering};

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
  for (PtClassification where : {PtClassification::cpu, PtClassification::geometry_shader,
                                  PtClassification::cpu_covering})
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

// Where a scene sits: at its own coordinates, moved far from the origin (as a grid whose Origin
// is 2^20 or 2^30), or shrunk to cells of 2^-30 (about 1e-9). Both maps are exact on the dyadic
// coordinates of the plate and the block (the random scene's points round to the offset's
// spacing, the same points for both renderers), and tau is divided by the scale so that every
// placement has the same image.
struct Placement {
  const char* name;
  double offset, scale;
};
constexpr Placement kAtOrigin{"", 0.0, 1.0};

ThickTetMesh placed(ThickTetMesh mesh, const Placement& where) {
  for (auto& p : mesh.points)
    for (double& x : p) x = where.offset + where.scale * x;
  return mesh;
}

struct Case {
  std::string name;
  Projection projection;
  int scene;  // 0 plate, 1 moving block, 2 random tets
  Placement where = kAtOrigin;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class ExactVsReference : public ::testing::TestWithParam<Case> {};

TEST_P(ExactVsReference, MaxAbsErrorAtMost1e3) {
  const Case c = GetParam();
  const ThickTetMesh original = c.scene == 0   ? test::constant_plate()
                                : c.scene == 1 ? test::moving_block()
                                               : synthetic::random_thick_tets(400, 7, 0.3);
  const ThickTetMesh mesh = placed(original, c.where);
  const double tau = (c.scene == 2 ? 0.8 : 0.3) / c.where.scale;
  const Camera cam = camera_for(volume_list(mesh, tau, PtVariant::exact), c.projection, 192);
  const ImageF ref = render_reference(volume_list(mesh, tau, PtVariant::exact), cam);
  ASSERT_GT(compare_images(ref, ImageF(192, 192), 3).max_abs, 0.1) << "nothing in view";
  if (c.where.scale != 1.0 || c.where.offset != 0.0) {
    // The reference (double, exact ray decisions) sees the same picture wherever the scene sits:
    // the comparison below then holds the PT renderer to the un-moved scene's bound.
    const double tau0 = c.scene == 2 ? 0.8 : 0.3;
    const DrawList at_origin = volume_list(original, tau0, PtVariant::exact);
    const ImageF ref0 = render_reference(at_origin, camera_for(at_origin, c.projection, 192));
    EXPECT_LE(compare_images(tone_map(ref), tone_map(ref0), -1).max_abs, 1e-3)
        << "the reference moves with the scene";
  }
  for (PtClassification where : {PtClassification::cpu, PtClassification::geometry_shader,
                                  PtClassification::cpu_covering})
    for (PtVariant v : {PtVariant::exact, PtVariant::cheap, PtVariant::plain, PtVariant::ray}) {
      DrawList list = volume_list(mesh, tau, v);
      list.classification = where;
      const ImageF pt = renderer(192).render(list, cam);
      const ImageMetrics depth = compare_images(pt, ref, 3);
      const ImageMetrics opacity = compare_images(tone_map(pt), tone_map(ref), 3);
      const ImageMetrics colour = compare_images(tone_map(pt), tone_map(ref), -1);
      std::printf("%-22s %-3s %-5s depth max %.3g rmse %.3g | opacity max %.3g psnr %.1f dB | "
                  "colour max %.3g\n",
                  c.name.c_str(), where == PtClassification::cpu ? "cpu" : where == PtClassification::cpu_covering ? "cov" : "gs", to_string(v),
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

// The orthographic ray path accumulates moments (D, Dt) per linear piece of the colour map and
// forms the colour after readback (render/src/gl/moments.hpp). DrawList::colour_moments = false
// forms the colour in the shader instead: the images must agree with each other and with the
// reference, and the stats must say which path ran.
TEST(OrthoRay, MomentsEqualColourInTheShader) {
  // Two step pairs: t in [0, 1] and in [1, 2], so that each tetrahedron lies in one piece of the
  // three-step map.
  const ThickTetMesh early = synthetic::random_thick_tets(300, 11, 0.3, 0.0, 1.0);
  const ThickTetMesh late = synthetic::random_thick_tets(300, 12, 0.3, 1.0, 2.0);
  const ColorMap two_steps = ColorMap::paper({0.0, 2.0});
  const ColorMap three_steps = ColorMap::paper({0.0, 1.0, 2.0});
  for (PtClassification where : kCoveringPaths)
  for (const ColorMap* map : {&two_steps, &three_steps}) {
    SCOPED_TRACE(to_string(where));
    DrawList list;
    list.variant = PtVariant::ray;
    list.classification = where;
    list.volumes = {{&early, 0.8, *map}, {&late, 0.8, *map}};
    DrawList shader_colour = list;
    shader_colour.colour_moments = false;
    const Camera cam = camera_for(list, Projection::orthographic, 160);
    PtStats moments_stats, shader_stats;
    const ImageF moments = renderer(160).render(list, cam, &moments_stats);
    const ImageF shader = renderer(160).render(shader_colour, cam, &shader_stats);
    const ImageF ref = render_reference(list, cam);
    const int pieces = int(map->colours.size()) - 1;
    EXPECT_EQ(moments_stats.moment_pieces, pieces);
    EXPECT_EQ(shader_stats.moment_pieces, 0);
    // Same optical model, two float summation orders: depths are below 2 and each pixel sums
    // fewer than 100 fragments of float (relative 6e-8 per operation), so 1e-4 is generous
    // while a wrong piece or coefficient gives errors of order 0.1.
    const ImageMetrics between = compare_images(moments, shader, -1);
    const ImageMetrics vs_ref = compare_images(tone_map(moments), tone_map(ref), -1);
    std::printf("%d pieces: moments vs shader colour max %.3g; vs reference (display) max %.3g\n",
                pieces, between.max_abs, vs_ref.max_abs);
    EXPECT_LE(between.max_abs, 1e-4);
    EXPECT_LE(vs_ref.max_abs, 1e-3);
    EXPECT_GT(compare_images(moments, ImageF(160, 160), 3).max_abs, 0.1) << "nothing drawn";
  }
  // Where moments do not apply: maximum compositing, different maps. And t outside the map's
  // knots: the clamped end is a constant piece, one piece of moments.
  DrawList maximum;
  maximum.variant = PtVariant::ray;
  maximum.compositing = Compositing::maximum;
  maximum.volumes = {{&early, 0.8, two_steps}};
  PtStats stats;
  renderer(160).render(maximum, camera_for(maximum, Projection::orthographic, 160), &stats);
  EXPECT_EQ(stats.moment_pieces, 0);
  DrawList two_maps = maximum;  // volumes with different maps: no common moments
  two_maps.compositing = Compositing::additive;
  two_maps.volumes = {{&early, 0.8, two_steps}, {&late, 0.8, ColorMap::constant({1, 0, 0})}};
  renderer(160).render(two_maps, camera_for(two_maps, Projection::orthographic, 160), &stats);
  EXPECT_EQ(stats.moment_pieces, 0);
  DrawList one_map = two_maps;
  one_map.volumes[1].colours = two_steps;
  renderer(160).render(one_map, camera_for(one_map, Projection::orthographic, 160), &stats);
  EXPECT_EQ(stats.moment_pieces, 1) << "the same map on both volumes: one piece";
  DrawList outside = maximum;
  outside.compositing = Compositing::additive;
  outside.volumes = {{&late, 0.8, ColorMap::paper({0.0, 0.5})}};
  const Camera cam = camera_for(outside, Projection::orthographic, 160);
  const ImageF clamped = renderer(160).render(outside, cam, &stats);
  EXPECT_EQ(stats.moment_pieces, 1);
  EXPECT_LE(compare_images(tone_map(clamped), tone_map(render_reference(outside, cam)), -1).max_abs,
            1e-3);
}

// Moments for any number of knots: the paper's map over K steps (knots at t = 0, 1, ..., K - 1) and
// one volume per step pair [i, i + 1] for i = -1 .. K - 1, the first and the last beyond the knots
// (the clamped ends, constant pieces). Every tetrahedron lies within one piece, so the whole list
// (K + 1 pieces, drawn in passes of two) must give the image of the colour in the shader and of
// the reference, and so must each pair alone (a streamed render: one piece, one pass).
TEST(Moments, AnyKnotCountEqualsColourInTheShader) {
  constexpr int kSize = 128;
  for (PtClassification where : kCoveringPaths)
  for (Projection projection : {Projection::orthographic, Projection::perspective})
    for (int knots : {1, 2, 3, 5, 12}) {
      const char* camera_name = projection == Projection::orthographic ? "ortho" : "persp";
      SCOPED_TRACE(std::to_string(knots) + " knots " + camera_name + " " + to_string(where));
      std::vector<double> times;
      for (int k = 0; k < knots; ++k) times.push_back(k);
      const ColorMap map = ColorMap::paper(times);
      std::vector<ThickTetMesh> pairs;
      for (int i = -1; i < knots; ++i)
        pairs.push_back(synthetic::random_thick_tets(120, std::uint64_t(100 + i), 0.3, i, i + 1));
      DrawList list;
      list.variant = PtVariant::ray;
      list.classification = where;
      for (const ThickTetMesh& m : pairs) list.volumes.push_back({&m, 2.4 / double(pairs.size()), map});
      const Camera cam = camera_for(list, projection, kSize);
      auto check = [&](const DrawList& moments_list, int pieces, const char* what) {
        DrawList shader_list = moments_list;
        shader_list.colour_moments = false;
        PtStats ms, ss;
        const ImageF moments = renderer(kSize).render(moments_list, cam, &ms);
        const ImageF shader = renderer(kSize).render(shader_list, cam, &ss);
        EXPECT_EQ(ms.moment_pieces, pieces) << what;
        EXPECT_EQ(ms.passes, (pieces + 1) / 2) << what;
        EXPECT_EQ(ms.shader_colour_tets, 0u) << what;
        EXPECT_EQ(ss.moment_pieces, 0) << what;
        // Same optical model and the same D, Dt per fragment; the colours differ by float rounding
        // only: per pixel, A D + B Dt summed over fragments (shader) or formed from the summed
        // moments (here), with |A|, |B| t <= 13 on the 12-knot map's end pieces (doubled end
        // colours, slope 1.2 at t = 11) cancelling to a colour <= 2 and depths D <= 2.5: some
        // 100 fragments x 6e-8 x 13 x 2.5 ~ 2e-4 in the worst case (1e-7 is typical). Each
        // piece's coefficients taken from the next piece give 0.004 to 0.17 here (0 only for the
        // one-colour map, whose one piece is its own neighbour).
        const ImageMetrics between = compare_images(moments, shader, -1);
        std::printf("%2d knots %s %-6s: moments vs shader colour max %.3g\n", knots, camera_name,
                    what, between.max_abs);
        EXPECT_LE(between.max_abs, 2e-4) << what;
        EXPECT_GT(compare_images(moments, ImageF(kSize, kSize), 3).max_abs, 0.01) << "nothing drawn";
        return moments;
      };
      const ImageF whole = check(list, knots == 1 ? 1 : knots + 1, "whole");
      const ImageMetrics vs_ref =
          compare_images(tone_map(whole), tone_map(render_reference(list, cam)), -1);
      std::printf("%2d knots %s whole : vs reference (display) max %.3g\n", knots, camera_name,
                  vs_ref.max_abs);
      EXPECT_LE(vs_ref.max_abs, 1e-3);
      for (std::size_t i : {std::size_t(0), pairs.size() / 2, pairs.size() - 1}) {
        DrawList one = list;
        one.volumes = {list.volumes[i]};
        check(one, 1, "pair");
      }
    }
}

// Tetrahedra whose t range spans knots (the map is not linear over them) go through the colour in
// the shader, in their own pass; the others still accumulate moments. Nothing is left out or drawn
// twice: the image equals that of the colour in the shader for the whole list.
TEST(Moments, TetrahedraSpanningKnotsTakeTheShaderPass) {
  const ColorMap map = ColorMap::paper({0.0, 1.0, 2.0, 3.0, 4.0});
  const ThickTetMesh within = synthetic::random_thick_tets(200, 21, 0.3, 1.0, 2.0);
  const ThickTetMesh spanning = synthetic::random_thick_tets(200, 22, 0.3, 0.5, 3.5);
  for (PtClassification where : kCoveringPaths)
  for (bool two_pieces : {true, false}) {
    SCOPED_TRACE(to_string(where));
    DrawList list;
    list.variant = PtVariant::ray;
    list.classification = where;
    // Two pieces touched ([1, 2] and a volume within [0.5, 1.5] spanning 1) or five.
    const ThickTetMesh narrow = synthetic::random_thick_tets(200, 23, 0.3, 0.5, 1.5);
    list.volumes = {{&within, 0.6, map}, {two_pieces ? &narrow : &spanning, 0.6, map}};
    DrawList shader_list = list;
    shader_list.colour_moments = false;
    const Camera cam = camera_for(list, Projection::orthographic, 128);
    PtStats ms;
    const ImageF moments = renderer(128).render(list, cam, &ms);
    const ImageF shader = renderer(128).render(shader_list, cam);
    EXPECT_GT(ms.shader_colour_tets, 0u);
    EXPECT_LT(ms.shader_colour_tets, 400u);
    EXPECT_GE(ms.moment_pieces, 1);
    const ImageMetrics between = compare_images(moments, shader, -1);
    std::printf("spanning (%s): %zu tets in the shader pass, %d passes, max %.3g\n",
                two_pieces ? "2 pieces" : "5 pieces", ms.shader_colour_tets, ms.passes,
                between.max_abs);
    EXPECT_LE(between.max_abs, 2e-4);  // as in AnyKnotCountEqualsColourInTheShader
  }
}

// The CPU's covering triangles are written by oneTBB in chunks, each packed from its own start and
// drawn in chunk order: the same corners in the same order at any thread count, so the same
// float sums per pixel. A chunk written at an offset that depended on the thread (a shared
// atomic counter) would reorder the triangles and change the images' last bits.
TEST(CpuCovering, SameImageAtAnyThreadCount) {
  // More tetrahedra than one chunk (1024) and one batch (32768) of the renderer.
  const ThickTetMesh mesh = synthetic::random_thick_tets(40000, 31, 0.05, 0.0, 1.0);
  DrawList list = volume_list(mesh, 0.3, PtVariant::ray);
  list.classification = PtClassification::cpu_covering;
  const Camera cam = camera_for(list, Projection::orthographic, 128);
  PtStats stats;
  const ImageF all_threads = renderer(128).render(list, cam, &stats);
  EXPECT_GT(stats.triangles, 39000u) << "drawn by the CPU path";
  ImageF one_thread;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = renderer(128).render(list, cam);
  }
  EXPECT_EQ(all_threads.data, one_thread.data);
  EXPECT_EQ(all_threads.data, renderer(128).render(list, cam).data) << "again";
  EXPECT_GT(compare_images(all_threads, ImageF(128, 128), 3).max_abs, 0.01) << "nothing drawn";
}

// render(list, camera, image) reuses the image's storage: every pixel must be rewritten, in the
// moments path (RG readback) and the colour path (RGBA readback) alike.
TEST(PtRenderer, RenderIntoAReusedImageLeavesNothingBehind) {
  const ThickTetMesh block = test::moving_block();
  const ThickTetMesh plate = test::constant_plate();
  for (PtVariant v : {PtVariant::ray, PtVariant::exact}) {
    const DrawList a = volume_list(block, 0.3, v), b = volume_list(plate, 0.3, v);
    const Camera cam = camera_for(a, Projection::orthographic, 128);
    ImageF reused;
    renderer(128).render(a, cam, reused);
    renderer(128).render(b, cam, reused);
    const ImageF fresh = renderer(128).render(b, cam);
    EXPECT_EQ(reused.data, fresh.data) << to_string(v);
    EXPECT_GT(compare_images(fresh, renderer(128).render(a, cam), 3).max_abs, 0.01)
        << "the two scenes must differ for the test to mean anything";
  }
}

// Boundary surfaces (rasterised triangles, each crossing adds a shaded weight) with a volume,
// wherever the scene sits: the same agreement with the reference as at the origin. Surfaces
// differ from the reference only at pixels whose centre is within rounding of a silhouette
// edge, so the bound is on the RMSE (a 40 dB PSNR allows about 15 such pixels of full error in
// 192^2); at 2^30 float positions rounded to 128 units lose the picture entirely.
TEST(SurfacesVsReference, AgreeWhereverTheSceneSits) {
  const TriMesh3 box = synthetic::boundary_triangles(synthetic::grid_tets(4, 3, 2));
  const ThickTetMesh block = test::moving_block();
  for (const Placement& where :
       {kAtOrigin, Placement{"at 2^20", 1048576.0, 1.0}, Placement{"at 2^30", 1073741824.0, 1.0},
        Placement{"cells of 2^-30", 0.0, 1.0 / 1073741824.0}})
    for (Projection p : {Projection::orthographic, Projection::perspective}) {
      SCOPED_TRACE(std::string(where.name) + (p == Projection::orthographic ? " ortho" : " persp"));
      TriMesh3 surface = box;
      for (auto& q : surface.points)
        for (double& x : q) x = where.offset + where.scale * x;
      const ThickTetMesh volume = placed(block, where);
      DrawList list = volume_list(volume, 0.3 / where.scale, PtVariant::ray);
      list.surfaces.push_back({&surface, {0.9f, 0.8f, 0.2f}, 0.5});
      const Camera cam = camera_for(list, p, 192);
      const ImageF ref = render_reference(list, cam);
      ASSERT_GT(compare_images(ref, ImageF(192, 192), 3).max_abs, 0.1) << "nothing in view";
      const ImageMetrics m =
          compare_images(tone_map(renderer(192).render(list, cam)), tone_map(ref), -1);
      std::printf("surfaces %-14s %s: max %.3g psnr %.1f dB\n", where.name[0] ? where.name : "at origin",
                  p == Projection::orthographic ? "ortho" : "persp", m.max_abs, m.psnr_db);
      EXPECT_GE(m.psnr_db, 40.0);
    }
}

// The three scenes under both projections at one placement.
std::vector<Case> scenes_at(const Placement& where) {
  std::vector<Case> cases;
  for (int scene : {0, 1, 2})
    for (Projection p : {Projection::orthographic, Projection::perspective})
      cases.push_back({std::string(scene == 0 ? "plate" : scene == 1 ? "moving_block" : "random") +
                           (p == Projection::orthographic ? "_ortho" : "_persp") + where.name,
                       p, scene, where});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ExactVsReference, ::testing::ValuesIn(scenes_at(kAtOrigin)),
                         [](const auto& info) { return info.param.name; });
// Far from the origin (float world coordinates would round to 1/8 and to 128 units) and tiny
// cells: the same bound as at the origin.
INSTANTIATE_TEST_SUITE_P(Offset, ExactVsReference,
                         ::testing::ValuesIn([] {
                           std::vector<Case> all;
                           for (const Placement& w :
                                {Placement{"_at_2p20", 1048576.0, 1.0},
                                 Placement{"_at_2p30", 1073741824.0, 1.0},
                                 Placement{"_cells_2m30", 0.0, 1.0 / 1073741824.0}})
                             for (const Case& c : scenes_at(w)) all.push_back(c);
                           return all;
                         }()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace tviv::render
