#include "tviv/render/auto_tau.hpp"

#include <stdexcept>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {

namespace {

// The estimate's camera: the same view volume (the projection depends on the aspect ratio
// only), about estimate_pixels along the longer side.
Camera estimate_camera(const Camera& camera, const AutoTauOptions& options) {
  Camera small = camera;
  const int longer = std::max(camera.width, camera.height);
  const double scale = double(std::max(8, options.estimate_pixels)) / double(longer);
  small.width = std::max(1, int(std::lround(camera.width * scale)));
  small.height = std::max(1, int(std::lround(camera.height * scale)));
  return small;
}

// Adds the reference integrator's per-pixel depths (tau = 1) to `total`.
void add_reference_depths(const ThickTetMesh& mesh, const Camera& small,
                          const AutoTauOptions& options, std::vector<double>& total) {
  DrawList list;
  list.volumes.push_back({&mesh, 1.0, ColorMap::constant({1, 1, 1})});
  list.variant = options.ignore_dt ? PtVariant::plain : PtVariant::exact;
  const ImageF depth = render_reference(list, small);
  for (std::size_t p = 0; p < depth.pixel_count(); ++p) total[p] += depth.data[p * 4 + 3];
}

// A point seen by the estimate: its pixel (column, row from the top, fractional) and the world
// area one pixel covers at its depth (orthographic: everywhere the same).
struct SeenPoint {
  double x = 0, y = 0, pixel_area = 0;
  bool visible = false;  // in front of the eye
};

// Per covered pixel, the mean over the pixel of the ray integral of dt (tau = 1), from the
// tetrahedra's masses: a tetrahedron carries integral of dt dV = volume x mean vertex dt (dt is
// linear on it), and a pixel's integral of (ray depth) dA over its footprint is that mass, so
// the pixel's mean depth is its mass over its footprint area. Each tetrahedron's mass is spread
// over sample points inside it, one per pixel its screen box spans (at most 64), each point's
// share divided by the footprint area at its own depth. Adds them to `total`.
void add_splat_depths(const ThickTetMesh& mesh, const Camera& small, const AutoTauOptions& options,
                      std::vector<double>& total) {
  const glm::dmat4 view = small.view(), vp = small.view_proj();
  const int w = small.width, h = small.height;
  const double tan_half = std::tan(glm::radians(small.fovy_degrees) / 2);
  const bool ortho = small.projection == Projection::orthographic;
  const double ortho_pixel = 2.0 * small.ortho_half_height / double(h);
  const glm::dvec3 origin(mesh.origin[0], mesh.origin[1], mesh.origin[2]);
  auto see = [&](const std::array<double, 3>& p) {
    SeenPoint s;
    const glm::dvec4 q(origin + glm::dvec3(p[0], p[1], p[2]), 1.0);  // world, as the camera
    const glm::dvec4 clip = vp * q;
    const double depth = -(view * q).z;
    if (!(clip.w > 0) || (!ortho && !(depth > 0))) return s;
    s.x = (clip.x / clip.w + 1.0) * 0.5 * double(w);
    s.y = (1.0 - clip.y / clip.w) * 0.5 * double(h);
    const double side = ortho ? ortho_pixel : 2.0 * depth * tan_half / double(h);
    s.pixel_area = side * side;
    s.visible = s.pixel_area > 0;
    return s;
  };
  std::vector<SeenPoint> seen(mesh.points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, seen.size(), 16384),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) seen[i] = see(mesh.points[i]);
                    });

  // Chunks of a fixed size, each with its own image, summed in chunk order: the estimate is the
  // same at any thread count.
  constexpr std::size_t kChunk = 1u << 16;
  const std::size_t chunks = (mesh.tets.size() + kChunk - 1) / kChunk;
  const std::size_t pixels = std::size_t(w) * std::size_t(h);
  std::vector<std::vector<double>> parts(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    std::vector<double>& image = parts[c];
    image.assign(pixels, 0.0);
    const std::size_t end = std::min(mesh.tets.size(), (c + 1) * kChunk);
    for (std::size_t t = c * kChunk; t < end; ++t) {
      const auto& tet = mesh.tets[t];
      const std::array<double, 3>& a = mesh.points[tet[0]];
      std::array<glm::dvec3, 3> e;
      for (int k = 0; k < 3; ++k) {
        const auto& b = mesh.points[tet[k + 1]];
        e[k] = glm::dvec3(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
      }
      const double volume = std::abs(glm::dot(e[0], glm::cross(e[1], e[2]))) / 6.0;
      double dt = 1.0;
      if (!options.ignore_dt)
        dt = 0.25 * (mesh.dt[tet[0]] + mesh.dt[tet[1]] + mesh.dt[tet[2]] + mesh.dt[tet[3]]);
      const double mass = volume * dt;
      if (mass == 0.0 || !std::isfinite(mass)) continue;
      const SeenPoint* v[4] = {&seen[tet[0]], &seen[tet[1]], &seen[tet[2]], &seen[tet[3]]};
      if (!(v[0]->visible && v[1]->visible && v[2]->visible && v[3]->visible)) continue;
      double x0 = v[0]->x, x1 = x0, y0 = v[0]->y, y1 = y0;
      for (int k = 1; k < 4; ++k)
        x0 = std::min(x0, v[k]->x), x1 = std::max(x1, v[k]->x), y0 = std::min(y0, v[k]->y),
        y1 = std::max(y1, v[k]->y);
      // One point per estimate pixel the screen box touches (most tetrahedra: one, the centroid).
      const double touched = (std::floor(x1) - std::floor(x0) + 1.0) * (std::floor(y1) - std::floor(y0) + 1.0);
      const int n = int(std::clamp(touched, 1.0, 64.0));
      for (int s = 0; s < n; ++s) {
        // Barycentric points of a fixed sequence (the centroid first), each 1/n of the mass.
        double l[4] = {0.25, 0.25, 0.25, 0.25};
        if (s > 0) {
          auto frac = [](double x) { return x - std::floor(x); };
          const double u = frac(0.5 + s * 0.6180339887498949);
          const double r = frac(0.5 + s * 0.7548776662466927);
          const double q = frac(0.5 + s * 0.5698402909980532);
          // Fold the unit cube into the simplex (sorted coordinates give barycentric weights).
          double c[3] = {u, r, q};
          std::sort(c, c + 3);
          l[0] = c[0], l[1] = c[1] - c[0], l[2] = c[2] - c[1], l[3] = 1.0 - c[2];
        }
        double x = 0, y = 0, area = 0;
        for (int k = 0; k < 4; ++k) x += l[k] * v[k]->x, y += l[k] * v[k]->y, area += l[k] * v[k]->pixel_area;
        const int px = int(std::floor(x)), py = int(std::floor(y));
        if (px < 0 || py < 0 || px >= w || py >= h) continue;
        image[std::size_t(py) * std::size_t(w) + std::size_t(px)] += mass / double(n) / area;
      }
    }
  });
  for (const auto& part : parts)
    for (std::size_t p = 0; p < pixels; ++p) total[p] += part[p];
}

}  // namespace

AutoTauEstimate::AutoTauEstimate(const Camera& camera, const AutoTauOptions& options)
    : options_(options), small_(estimate_camera(camera, options)),
      depth_(std::size_t(small_.width) * std::size_t(small_.height), 0.0) {
  if (options.rule == AutoTauRule::image)
    throw std::invalid_argument("AutoTauEstimate: the image rule takes the drawn frame (tau_from_depth_image)");
}

void AutoTauEstimate::add(const ThickTetMesh& piece) {
  if (piece.tets.empty()) return;
  if (options_.rule == AutoTauRule::reference) add_reference_depths(piece, small_, options_, depth_);
  else add_splat_depths(piece, small_, options_, depth_);
}

double AutoTauEstimate::finish() const {
  std::vector<double> covered;
  for (double d : depth_)
    if (d > 0) covered.push_back(d);
  return tau_from_covered_depths(std::move(covered), options_);
}

double tau_from_depth_image(const ImageF& depth, const AutoTauOptions& options) {
  std::vector<double> covered;
  for (std::size_t i = 3; i < depth.data.size(); i += 4)
    if (depth.data[i] > 0) covered.push_back(depth.data[i]);
  return tau_from_covered_depths(std::move(covered), options);
}

double tau_from_covered_depths(std::vector<double> covered, const AutoTauOptions& options) {
  if (covered.empty()) return 0.0;
  const double q = std::clamp(options.percentile, 0.0, 1.0);
  const auto k = std::size_t(std::lround(q * double(covered.size() - 1)));
  std::nth_element(covered.begin(), covered.begin() + std::ptrdiff_t(k), covered.end());
  const double target = std::clamp(options.target_opacity, 1e-6, 1.0 - 1e-6);
  return -std::log(1.0 - target) / covered[k];
}

double auto_tau(const ThickTetMesh& mesh, const Camera& camera, const AutoTauOptions& options) {
  AutoTauEstimate estimate(camera, options);
  estimate.add(mesh);
  return estimate.finish();
}

}  // namespace tviv::render
