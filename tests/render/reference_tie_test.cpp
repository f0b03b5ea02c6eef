// The reference integrator's tie rule: a pixel ray that lies exactly in a face shared by two
// tetrahedra, runs along an edge shared by four, or crosses an edge shared by two surface
// triangles, is counted once. Each scene is built so that the pixel-centre ray is exactly on the
// shared face / edge in double precision (small integers and powers of two), and the expected
// depth is the analytic one for the union: without the rule the ray is counted by every
// primitive around it (2x or 4x the depth).
#include <gtest/gtest.h>

#include <cmath>

#include "tviv/render/camera.hpp"
#include "tviv/render/draw_list.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

// 5 x 5 pixels of 1 x 1 world units looking down -z: the centre pixel's ray is x = y = 0.
Camera axis_camera() {
  Camera cam;
  cam.projection = Projection::orthographic;
  cam.eye = {0, 0, 10};
  cam.target = {0, 0, 0};
  cam.up = {0, 1, 0};
  cam.ortho_half_height = 2.5;
  cam.width = cam.height = 5;
  cam.near_plane = 1;
  cam.far_plane = 20;
  return cam;
}

ThickTetMesh mesh_of(std::vector<std::array<double, 3>> points,
                     std::vector<std::array<std::uint32_t, 4>> tets) {
  ThickTetMesh m;
  m.points = std::move(points);
  m.t.assign(m.points.size(), 0.0);
  m.dt.assign(m.points.size(), 1.0);  // depth = tau x length
  m.tets = std::move(tets);
  m.tet_class.assign(m.tets.size(), 0);
  m.tet_source.assign(m.tets.size(), 0);
  return m;
}

double centre_depth(const DrawList& list) {
  const Camera cam = axis_camera();
  const Ray ray = pixel_ray(cam, glm::inverse(cam.view_proj()), 2, 2);
  // The scenes rely on the centre ray being exactly the z axis.
  EXPECT_EQ(ray.origin.x, 0.0);
  EXPECT_EQ(ray.origin.y, 0.0);
  EXPECT_EQ(ray.direction.x, 0.0);
  EXPECT_EQ(ray.direction.y, 0.0);
  return render_reference(list, cam).pixel(2, 2)[3];
}

DrawList volume(const ThickTetMesh& m, double tau) {
  DrawList list;
  list.volumes.push_back({&m, tau, ColorMap::constant({1, 1, 1})});
  return list;
}

TEST(ReferenceTieRule, RayInASharedFaceIsCountedOnce) {
  // Two tetrahedra on either side of the face A B C in the plane x = 0; the z axis crosses that
  // face from z = -2 to z = 2, inside the union (a bipyramid): length 4.
  const ThickTetMesh m = mesh_of({{0, -2, -2}, {0, 2, -2}, {0, 0, 2}, {1, 0, 0}, {-1, 0, 0}},
                                 {{0, 1, 2, 3}, {0, 1, 2, 4}});
  const double tau = 0.25;
  EXPECT_DOUBLE_EQ(centre_depth(volume(m, tau)), tau * 4.0);
  // Each tetrahedron alone: the ray is on its boundary, and the rule gives it to exactly one.
  const ThickTetMesh a = mesh_of(m.points, {m.tets[0]}), b = mesh_of(m.points, {m.tets[1]});
  const double da = centre_depth(volume(a, tau)), db = centre_depth(volume(b, tau));
  EXPECT_DOUBLE_EQ(da + db, tau * 4.0);
  EXPECT_TRUE(da == 0.0 || db == 0.0) << da << " " << db;
}

TEST(ReferenceTieRule, RayAlongAnEdgeSharedByFourIsCountedOnce) {
  // An octahedron cut into four tetrahedra around its vertical axis (0,0,-2)-(0,0,2): the centre
  // ray runs along the shared edge (the line meets every one of the four closed tetrahedra).
  const ThickTetMesh m = mesh_of(
      {{0, 0, -2}, {0, 0, 2}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}},
      {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 5}, {0, 1, 5, 2}});
  const double tau = 0.5;
  EXPECT_DOUBLE_EQ(centre_depth(volume(m, tau)), tau * 4.0);
}

TEST(ReferenceTieRule, RayThroughASharedSurfaceEdgeCrossesOneTriangle) {
  // Two mirror-image triangles sharing the edge (0,-2,0)-(0,2,0), which the centre ray crosses.
  TriMesh3 surface;
  surface.points = {{0, -2, 0}, {0, 2, 0}, {2, 0, 1}, {-2, 0, 1}};
  surface.triangles = {{0, 1, 2}, {1, 0, 3}};
  DrawList list;
  list.surfaces.push_back({&surface, {1, 1, 1}, 0.5});
  // Normal of either triangle: (1, 0, -2) / sqrt 5 up to sign; shade 0.3 + 0.7 |n . (0,0,-1)|.
  const double shade = 0.3 + 0.7 * 2.0 / std::sqrt(5.0);
  EXPECT_NEAR(centre_depth(list), 0.5 * shade, 1e-6);  // float image; one crossing, not two
}

}  // namespace
}  // namespace tviv::render
