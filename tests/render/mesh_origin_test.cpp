// Meshes whose points are relative to an origin far from (0, 0, 0) (meshes.hpp): both renderers
// draw them where origin + p puts them. The moving block stored relative to (2^30, 2^30, 0),
// seen by the camera fitted to it, gives the image of the block at (0, 0, 0).
#include <gtest/gtest.h>

#include "render_fixtures.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

GlRenderer& renderer(int size) {
  // Never destroyed, as in pt_accuracy_test (Mesa's exit handlers run before a static's
  // destructor would).
  static GlRenderer* r = new GlRenderer(size, size);
  r->resize(size, size);
  return *r;
}

TEST(MeshOrigin, BothRenderersDrawRelativePointsAtTheirWorldPositions) {
  const ThickTetMesh near = test::moving_block();
  ThickTetMesh far = near;
  far.origin = {0x1p30, 0x1p30, 0.0};  // same relative points
  const double tau = 0.3;
  const DrawList list0 = test::volume_list(near, tau, PtVariant::exact);
  const DrawList list1 = test::volume_list(far, tau, PtVariant::exact);
  const Camera cam0 = test::camera_for(list0, Projection::perspective, 96);
  const Camera cam1 = test::camera_for(list1, Projection::perspective, 96);
  // The camera is fitted to the world box: it moved with the origin.
  EXPECT_NEAR(cam1.target.x - cam0.target.x, 0x1p30, 1e-3);
  const ImageF ref0 = render_reference(list0, cam0);
  ASSERT_GT(compare_images(ref0, ImageF(96, 96), 3).max_abs, 0.1) << "nothing in view";
  // 1e-3: pt_accuracy_test's bound for the exact variants against the reference.
  EXPECT_LE(compare_images(tone_map(render_reference(list1, cam1)), tone_map(ref0), -1).max_abs,
            1e-3);
  for (PtClassification where : {PtClassification::cpu, PtClassification::geometry_shader}) {
    DrawList l0 = list0, l1 = list1;
    l0.classification = l1.classification = where;
    const ImageF pt0 = renderer(96).render(l0, cam0);
    const ImageF pt1 = renderer(96).render(l1, cam1);
    EXPECT_LE(compare_images(tone_map(pt0), tone_map(ref0), -1).max_abs, 1e-3) << to_string(where);
    EXPECT_LE(compare_images(tone_map(pt1), tone_map(ref0), -1).max_abs, 1e-3) << to_string(where);
  }
}

}  // namespace
}  // namespace tviv::render
