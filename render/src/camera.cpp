#include "tviv/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace tviv::render {

glm::dmat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::dmat4 Camera::proj() const {
  const double aspect = double(width) / double(height);
  if (projection == Projection::orthographic) {
    const double h = ortho_half_height, w = h * aspect;
    return glm::ortho(-w, w, -h, h, near_plane, far_plane);
  }
  return glm::perspective(glm::radians(fovy_degrees), aspect, near_plane, far_plane);
}

Ray pixel_ray(const Camera& camera, const glm::dmat4& inv, int x, int row) {
  const double wx = x + 0.5, wy = camera.height - row - 0.5;
  const double nx = 2.0 * wx / camera.width - 1.0, ny = 2.0 * wy / camera.height - 1.0;
  glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0);
  glm::dvec4 b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
  const glm::dvec3 pa = glm::dvec3(a) / a.w, pb = glm::dvec3(b) / b.w;
  return Ray{pa, glm::normalize(pb - pa)};
}

Camera fit_camera(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                  const glm::dvec3& direction, Projection projection, int width, int height,
                  double fovy_degrees) {
  Camera cam;
  cam.projection = projection;
  cam.width = width;
  cam.height = height;
  cam.fovy_degrees = fovy_degrees;
  const glm::dvec3 l(lo[0], lo[1], lo[2]), h(hi[0], hi[1], hi[2]);
  const glm::dvec3 centre = 0.5 * (l + h);
  const double radius = std::max(1e-12, 0.5 * glm::length(h - l));
  const glm::dvec3 dir = glm::normalize(direction);
  // An up vector not parallel to the view direction.
  cam.up = std::abs(dir.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  cam.target = centre;
  const double aspect = double(width) / double(height);
  // Half extent of the box's projection on the screen axes, so the box fills the view.
  const glm::dvec3 right = glm::normalize(glm::cross(dir, cam.up));
  const glm::dvec3 up = glm::cross(right, dir);
  double half_w = 0, half_h = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 c((i & 1) ? h.x : l.x, (i & 2) ? h.y : l.y, (i & 4) ? h.z : l.z);
    half_w = std::max(half_w, std::abs(glm::dot(c - centre, right)));
    half_h = std::max(half_h, std::abs(glm::dot(c - centre, up)));
  }
  const double half = 1.05 * std::max({half_h, half_w / aspect, 1e-12});
  if (projection == Projection::orthographic) {
    cam.ortho_half_height = half;
    cam.eye = centre - dir * (3.0 * radius);
    cam.near_plane = radius;
    cam.far_plane = 5.0 * radius;
  } else {
    const double distance = half / std::tan(glm::radians(fovy_degrees) / 2.0) + radius;
    cam.eye = centre - dir * distance;
    // The floor is relative to the box: an absolute one would clip a box of 1e-9 cells.
    cam.near_plane = std::max(1e-6 * radius, distance - 1.5 * radius);
    cam.far_plane = distance + 1.5 * radius;
  }
  return cam;
}

}  // namespace tviv::render
