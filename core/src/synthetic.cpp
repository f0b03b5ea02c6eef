#include "tviv/core/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <random>

#include "tviv/core/error.hpp"

namespace tviv {

namespace {

using FieldFn = std::function<double(const Vec3&, double)>;

struct Blob {
  Vec3 start, velocity;
  double radius, amplitude, birth, death;  // alive for birth <= t <= death, fading in/out
};

// f(p, t) = sum_i A_i w_i(t) exp(-|p - (c_i + v_i t)|^2 / r_i^2): Gaussian blobs that move
// (two of them towards each other so they merge), and whose weight w_i(t) ramps from 0 to 1 and
// back over [birth, death], so features appear and vanish over time.
std::vector<Blob> make_blobs(std::uint64_t seed, double t_end) {
  std::vector<Blob> blobs{
      {{0.25, 0.5, 0.5}, {0.08, 0.0, 0.0}, 0.18, 60.0, -1e9, 1e9},   // these two merge
      {{0.75, 0.5, 0.5}, {-0.08, 0.0, 0.0}, 0.18, 60.0, -1e9, 1e9},
      {{0.5, 0.2, 0.3}, {0.0, 0.05, 0.0}, 0.12, 50.0, 0.3 * t_end, 1e9},  // appears
      {{0.5, 0.8, 0.7}, {0.0, 0.0, -0.05}, 0.14, 50.0, -1e9, 0.7 * t_end},  // vanishes
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  for (Blob& b : blobs)
    for (double& c : b.start) c += jitter(rng);
  return blobs;
}

double blob_weight(const Blob& b, double t) {
  const double fade = 1.0;  // one time unit to fade in or out
  double w = 1.0;
  if (t < b.birth + fade) w = std::clamp((t - b.birth) / fade, 0.0, 1.0);
  if (t > b.death - fade) w = std::min(w, std::clamp((b.death - t) / fade, 0.0, 1.0));
  return w;
}

// Marschner-Lobb (1994) with a time-varying phase:
//   f(x,y,z,t) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2+y^2), t))) / (2 (1 + alpha)),
//   rho_r(r, t) = cos(2 pi f_M cos(pi r / 2) + omega t), on [-1, 1]^3, f_M = 6, alpha = 0.25.
double marschner_lobb(const Vec3& p, double t) {
  constexpr double fM = 6.0, a = 0.25, omega = std::numbers::pi / 2;
  const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const double rho = std::cos(2 * std::numbers::pi * fM * std::cos(std::numbers::pi * r / 2) +
                              omega * t);
  return (1 - std::sin(std::numbers::pi * p[2] / 2) + a * (1 + rho)) / (2 * (1 + a));
}

// A regular grid spanning `lo`..`hi` with `dims` nodes.
RegularGrid box_grid(const Index3& dims, const Vec3& lo, const Vec3& hi) {
  RegularGrid g;
  g.dims = dims;
  g.origin = lo;
  for (int a = 0; a < 3; ++a) g.spacing[a] = (hi[a] - lo[a]) / double(std::max<std::int64_t>(1, dims[a] - 1));
  return g;
}

// An O-grid around a tapered cylinder: radius r0(z) = 0.5 - 0.2 z (z in [0, 1]) to an outer
// radius 2.5, nodes (i around, j out, k up); the angular seam duplicates no node (the last
// angle stops one step short of 2 pi, so the grid is open there like a C-grid cut).
CurvilinearGrid tapered_cylinder_grid(const Index3& dims) {
  CurvilinearGrid g;
  g.dims = dims;
  g.points.resize(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  for (std::int64_t k = 0; k < dims[2]; ++k)
    for (std::int64_t j = 0; j < dims[1]; ++j)
      for (std::int64_t i = 0; i < dims[0]; ++i) {
        const double z = double(k) / double(dims[2] - 1);
        const double r0 = 0.5 - 0.2 * z, r1 = 2.5;
        const double s = double(j) / double(dims[1] - 1);
        const double r = r0 + (r1 - r0) * s * s;  // clustered near the wall
        const double theta = 2 * std::numbers::pi * double(i) / double(dims[0]);
        g.points[structured_node(dims, i, j, k)] = {r * std::cos(theta), r * std::sin(theta), z};
      }
  return g;
}

// Flow past the cylinder: a wake of vortices shed alternately, advected downstream (+x):
//   f = exp(-|p - c|^2 / 0.1) summed over vortex centres c_n(t) = (0.8 + 0.6 n + 0.6 t, +-0.35, z)
//   with alternating sign, plus 0.5 (the free stream).
double cylinder_wake(const Vec3& p, double t) {
  double f = 0.5;
  for (int n = -2; n < 4; ++n) {
    const double cx = 0.8 + 0.6 * n + 0.6 * std::fmod(t, 1.0);
    const double cy = (n % 2 == 0) ? 0.35 : -0.35;
    const double d2 = (p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy);
    f += ((n % 2 == 0) ? 1.0 : -1.0) * 0.5 * std::exp(-d2 / 0.1) * (1.0 - 0.3 * p[2]);
  }
  return f;
}

// The sum of the blobs at p, t (the formula above make_blobs).
double blob_field(const std::vector<Blob>& blobs, const Vec3& p, double t) {
  double f = 0;
  for (const Blob& b : blobs) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = b.start[a] + b.velocity[a] * t;
      d2 += (p[a] - c) * (p[a] - c);
    }
    f += b.amplitude * blob_weight(b, t) * std::exp(-d2 / (b.radius * b.radius));
  }
  return f;
}

struct Recipe {
  SyntheticInfo info;
  Index3 default_dims;
  int default_steps;
  std::function<Grid(const Index3&, const SyntheticOptions&)> grid;
  std::function<FieldFn(const SyntheticOptions&, double t_end)> field;
};

const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> all = [] {
    std::vector<Recipe> r;
    // The paper's test function (Table 3: 2 x 20 x 10 x 10): a linear ramp moving in time,
    //   f(x, y, z, t) = x + 4 t on x in [0, 19] (unit spacing), so [8, 12] slides by 4 per step.
    r.push_back({{"ramp", "the paper's test function: linear ramp f = x + 4t, 20x10x10, 2 steps",
                  {8.0, 12.0}},
                 {20, 10, 10},
                 2,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return box_grid(d, {0, 0, 0}, {double(d[0] - 1), double(d[1] - 1), double(d[2] - 1)});
                 },
                 [](const SyntheticOptions&, double) -> FieldFn {
                   return [](const Vec3& p, double t) { return p[0] + 4.0 * t; };
                 }});
    // The paper's constant plate (Figures 4 and 7): f = plate_value everywhere, on a thin
    // 16 x 16 x 2 plate; any interval containing the value is inside in every cell.
    r.push_back({{"constant-plate", "constant f on a 16x16x2 plate (the paper's Figures 4, 7)",
                  {0.5, 1.5}},
                 {16, 16, 2},
                 2,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return box_grid(d, {0, 0, 0}, {double(d[0] - 1), double(d[1] - 1), double(d[2] - 1)});
                 },
                 [](const SyntheticOptions& o, double) -> FieldFn {
                   const double v = o.plate_value;
                   return [v](const Vec3&, double) { return v; };
                 }});
    // A field linear in space-time, f = a x + b y + c z + d t, on [0, 1]^3 (16^3 nodes): the
    // interval volume is a slab whose 4-volume inside the domain has a closed form.
    r.push_back({{"linear", "f = a x + b y + c z + d t on [0,1]^3 (the exactness check)",
                  {1.0, 2.0}},
                 {16, 16, 16},
                 2,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return box_grid(d, {0, 0, 0}, {1, 1, 1});
                 },
                 [](const SyntheticOptions& o, double) -> FieldFn {
                   const auto c = o.linear;
                   return [c](const Vec3& p, double t) {
                     return c[0] * p[0] + c[1] * p[1] + c[2] * p[2] + c[3] * t;
                   };
                 }});
    r.push_back({{"blobs", "moving, merging, appearing and vanishing Gaussian blobs on [0,1]^3",
                  {20.0, 40.0}},
                 {32, 32, 32},
                 3,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return box_grid(d, {0, 0, 0}, {1, 1, 1});
                 },
                 [](const SyntheticOptions& o, double t_end) -> FieldFn {
                   auto blobs = std::make_shared<std::vector<Blob>>(make_blobs(o.seed, t_end));
                   return [blobs](const Vec3& p, double t) { return blob_field(*blobs, p, t); };
                 }});
    r.push_back({{"marschner-lobb", "Marschner-Lobb on [-1,1]^3 with phase omega t, omega = pi/2",
                  {0.4, 0.6}},
                 {41, 41, 41},
                 2,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return box_grid(d, {-1, -1, -1}, {1, 1, 1});
                 },
                 [](const SyntheticOptions&, double) -> FieldFn { return marschner_lobb; }});
    r.push_back({{"tapered-cylinder",
                  "curvilinear O-grid around a tapered cylinder with a shed vortex wake",
                  {0.7, 0.9}},
                 {48, 24, 12},
                 2,
                 [](const Index3& d, const SyntheticOptions&) -> Grid {
                   return tapered_cylinder_grid(d);
                 },
                 [](const SyntheticOptions&, double) -> FieldFn { return cylinder_wake; }});
    // TetGen meshes carrying the blob field mapped onto them (sphere: [-1,1] -> [0,1]).
    for (const std::string shape : {"box", "sphere"}) {
      r.push_back({{"tet-" + shape, "TetGen mesh of a " + shape + " carrying moving blobs",
                    {20.0, 40.0}},
                   {0, 0, 0},
                   2,
                   [shape](const Index3&, const SyntheticOptions& o) -> Grid {
                     return tetgen_mesh(shape, o.tet_max_volume > 0 ? o.tet_max_volume : 0.0005);
                   },
                   [shape](const SyntheticOptions& o, double t_end) -> FieldFn {
                     auto blobs = std::make_shared<std::vector<Blob>>(make_blobs(o.seed, t_end));
                     const bool sphere = shape == "sphere";
                     return [blobs, sphere](const Vec3& q, double t) {
                       Vec3 p = q;
                       if (sphere)
                         for (double& c : p) c = 0.5 * (c + 1.0);
                       return blob_field(*blobs, p, t);
                     };
                   }});
    }
    return r;
  }();
  return all;
}

}  // namespace

const std::vector<SyntheticInfo>& synthetic_fields() {
  static const std::vector<SyntheticInfo> infos = [] {
    std::vector<SyntheticInfo> v;
    for (const Recipe& r : recipes()) v.push_back(r.info);
    return v;
  }();
  return infos;
}

bool is_synthetic_name(const std::string& name) {
  for (const Recipe& r : recipes())
    if (r.info.name == name) return true;
  return false;
}

TimeSeries make_synthetic_series(const std::string& name, const SyntheticOptions& options) {
  const Recipe* recipe = nullptr;
  for (const Recipe& r : recipes())
    if (r.info.name == name) recipe = &r;
  if (!recipe) {
    std::string names;
    for (const Recipe& r : recipes()) names += (names.empty() ? "" : ", ") + r.info.name;
    throw InputError("synthetic:" + name, "", "unknown synthetic field; known: " + names);
  }
  const std::string source = "synthetic:" + name;
  Index3 dims = recipe->default_dims;
  for (int a = 0; a < 3; ++a)
    if (options.dims[a] != 0) dims[a] = options.dims[a];
  if (recipe->default_dims[0] != 0) {
    for (std::int64_t d : dims)
      if (d < 2) throw InputError(source, "dims", "each dimension must be at least 2");
    checked_node_count(dims, source, std::int64_t{1} << 30);
  }
  const int steps = options.steps > 0 ? options.steps : recipe->default_steps;
  if (!(options.time_step > 0) || !std::isfinite(options.time_step) || !std::isfinite(options.t0))
    throw InputError(source, "time step", "must be positive and finite");
  auto grid = std::make_shared<const Grid>(recipe->grid(dims, options));
  const double t_end = options.t0 + options.time_step * (steps - 1);
  const FieldFn field = recipe->field(options, t_end);
  std::vector<TimeStep> series_steps;
  for (int k = 0; k < steps; ++k) {
    const double t = options.t0 + options.time_step * k;
    series_steps.push_back(TimeStep{t, source + "[" + std::to_string(k) + "]", [grid, field, t] {
                                      const std::int64_t n = node_count(*grid);
                                      std::vector<double> v(static_cast<std::size_t>(n));
                                      for (std::int64_t i = 0; i < n; ++i)
                                        v[i] = field(node_position(*grid, i), t);
                                      return v;
                                    }});
  }
  return TimeSeries(grid, std::move(series_steps), name);
}

}  // namespace tviv
