#pragma once
// Cameras (GLM): orthographic or perspective, explicit or fitted to a bounding box. Rays through
// pixel centres in double precision for the reference integrator, matching OpenGL's convention
// (pixel (x, row) centre at window (x + 0.5, height - row - 0.5)).
#include <array>

#include <glm/glm.hpp>

namespace tviv::render {

enum class Projection { orthographic, perspective };

struct Camera {
  Projection projection = Projection::orthographic;
  glm::dvec3 eye{0, 0, 10}, target{0, 0, 0}, up{0, 1, 0};
  double ortho_half_height = 1.0;  // orthographic: half the view height in world units
  double fovy_degrees = 30.0;      // perspective: vertical field of view
  double near_plane = 0.1, far_plane = 100.0;
  int width = 512, height = 512;

  glm::dmat4 view() const;
  glm::dmat4 proj() const;
  glm::dmat4 view_proj() const { return proj() * view(); }
  glm::dvec3 forward() const { return glm::normalize(target - eye); }
};

struct Ray {
  glm::dvec3 origin, direction;  // direction has unit length
};

// The ray through the centre of pixel (x, row), row 0 at the top of the image.
Ray pixel_ray(const Camera& camera, const glm::dmat4& inverse_view_proj, int x, int row);

// A camera looking at the box [lo, hi] from `direction` (pointing from the eye to the box), with
// the box filling the view with a 5 % margin.
Camera fit_camera(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                  const glm::dvec3& direction, Projection projection, int width, int height,
                  double fovy_degrees = 30.0);

}  // namespace tviv::render
