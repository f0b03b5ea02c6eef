// Issue 14: a series drawn pair by pair (each step pair extracted, projected, drawn and dropped,
// the depth images accumulated, tau applied at the end) gives the image of the whole volume
// drawn at once, to float rounding; and the automatic tau accumulated over the pairs is the
// whole volume's.
//
// Two comparisons, because tau enters the renderer's shader before a fragment's segment is
// integrated (tau dt is a linear function evaluated along the ray in float, with cancellation):
//  1. The accumulation, exactly bounded: the whole volume drawn at tau 1 in one frame and scaled
//     against the pairs drawn at tau 1, summed and scaled. Both sum the same non-negative
//     per-fragment depths in float32 (the framebuffer's blending) in different association (the
//     whole frame in primitive order; per pair, then pair by pair). A float sum of n
//     non-negative terms is within (n - 1) u of the exact sum, relative to it (u = 2^-24), so the
//     two differ by at most 2 (n - 1) u D, plus a rounding or two of the final scaling (8 u, with
//     room). n is bounded by the tetrahedra whose screen box holds the pixel (counted below).
//     With the moments path the colour channels are formed from D and its first moment in t
//     (D_c = A D + B Dt), which multiplies the bound by K = 1 + max |A| + |B| max|t| over the
//     map's pieces. Under maximum compositing both take the max of the same terms: equal.
//  2. Against the image drawn at the scene's tau in one frame (what the renderer did before):
//     display values within 1e-3, the renderer's own accuracy against the exact reference
//     (pt_accuracy_test), since drawing at tau 1 changes each fragment's float evaluation by
//     that order at most. The CPU reference integrates in double: there 2 (n + 4) u D holds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/accumulate.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::render {
namespace {

constexpr double kUnit = 1.0 / 16777216.0;  // 2^-24, float's unit roundoff

TimeSeries blobs(int steps) {
  SyntheticOptions o;
  o.dims = {14, 14, 14};
  o.steps = steps;
  return make_synthetic_series("blobs", o);
}

std::vector<double> times_of(const TimeSeries& s) {
  std::vector<double> t;
  for (std::size_t k = 0; k < s.step_count(); ++k) t.push_back(s.time(k));
  return t;
}

// Per pixel, how many tetrahedra have a screen box holding it (an upper bound on the fragments
// a pixel sums), with one pixel of margin.
std::vector<int> box_counts(const ThickTetMesh& mesh, const Camera& camera) {
  const glm::dmat4 vp = camera.view_proj();
  const int w = camera.width, h = camera.height;
  std::vector<int> count(std::size_t(w) * h, 0);
  const auto world = world_points(mesh);
  for (const auto& tet : mesh.tets) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (auto v : tet) {
      const glm::dvec4 c = vp * glm::dvec4(world[v][0], world[v][1], world[v][2], 1.0);
      const double x = (c.x / c.w + 1) * 0.5 * w, y = (1 - c.y / c.w) * 0.5 * h;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const int i0 = std::max(0, int(std::floor(x0)) - 1), i1 = std::min(w - 1, int(std::floor(x1)) + 1);
    const int j0 = std::max(0, int(std::floor(y0)) - 1), j1 = std::min(h - 1, int(std::floor(y1)) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[std::size_t(j) * w + i];
  }
  return count;
}

// K above: 1, or with the moments path 1 + max |A| + |B| max|t| over the map's linear pieces.
double colour_factor(const ColorMap& map) {
  double k = 0, tmax = 0;
  for (double t : map.times) tmax = std::max(tmax, std::abs(t));
  for (std::size_t i = 0; i + 1 < map.times.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double slope = (map.colours[i + 1][c] - map.colours[i][c]) / (map.times[i + 1] - map.times[i]);
      k = std::max(k, std::abs(map.colours[i][c] - slope * map.times[i]) + std::abs(slope) * tmax);
    }
  return 1 + k;
}

struct Case {
  int steps;
  Compositing compositing;
  bool reference;
};

class StreamedRender : public ::testing::TestWithParam<Case> {};

TEST_P(StreamedRender, EqualsTheWholeVolumeImageToFloatRounding) {
  const Case c = GetParam();
  const TimeSeries series = blobs(c.steps);
  const GridTables tables = make_grid_tables(series.grid());
  const ExtractOptions eo = interval_options(20, 40);
  const ProjectOptions po = projection_options(series.grid());
  const ThickTetMesh whole = project_simplices(extract_series(series, 20, 40), po, ProjectionKernel::filtered);
  ASSERT_GT(whole.tets.size(), 10000u);
  const ColorMap colours = ColorMap::paper(times_of(series));
  const auto gb = grid_bounds(series.grid());
  const int size = c.reference ? 32 : 96;
  const Camera camera = fit_camera(gb[0], gb[1], {0.35, -0.55, -1.0}, Projection::orthographic, size, size);
  const double tau = auto_tau(whole, camera);
  ASSERT_GT(tau, 0);

  DrawList list;
  list.variant = PtVariant::ray;
  list.compositing = c.compositing;
  std::unique_ptr<GlRenderer> gl;
  if (!c.reference) gl = std::make_unique<GlRenderer>(size, size);
  auto draw = [&](const ThickTetMesh& mesh, double t) {
    DrawList l = list;
    l.volumes.push_back({&mesh, t, colours});
    return c.reference ? render_reference(l, camera) : gl->render(l, camera);
  };
  const ImageF at_tau = draw(whole, tau);
  const ImageF at_once = scaled_depth(draw(whole, 1.0), tau);

  // Streamed: drawn at tau 1 pair by pair, the tau estimate accumulated over the same pass.
  DepthAccumulator sum(size, size, c.compositing);
  AutoTauEstimate estimate(camera);
  std::size_t pairs = 0, tets = 0;
  stream_projection(series, tables, eo, po, ProjectionKernel::filtered, [&](const ProjectedPair& p) {
    ++pairs, tets += p.tets.tets.size();
    estimate.add(p.tets);
    sum.add(draw(p.tets, 1.0));
  });
  EXPECT_EQ(pairs, series.step_count() - 1);
  EXPECT_EQ(tets, whole.tets.size());
  // The estimate sums the same masses per pixel in double in another association: the median
  // pixel's depth, and so tau, agree to double rounding (1e-12 leaves room for ~1e4 terms).
  const double streamed_tau = estimate.finish();
  EXPECT_NEAR(streamed_tau, tau, 1e-12 * tau);
  const ImageF streamed = sum.result(streamed_tau);

  const std::vector<int> n = box_counts(whole, camera);
  const bool moments = !c.reference && c.compositing == Compositing::additive && colours.colours.size() <= 3;
  const double k = moments ? colour_factor(colours) : 1.0;
  double worst_ratio = 0, largest = 0;
  std::size_t covered = 0;
  for (std::size_t p = 0; p < at_once.pixel_count(); ++p) {
    const double d = std::max(at_once.data[p * 4 + 3], streamed.data[p * 4 + 3]);
    covered += d > 0;
    largest = std::max(largest, d);
    const double terms = c.compositing == Compositing::maximum ? -4.0 : double(n[p]);
    for (int ch = 0; ch < 4; ++ch) {
      const double a = at_once.data[p * 4 + ch], b = streamed.data[p * 4 + ch];
      const double bound = (2 * terms + 8) * kUnit * (ch == 3 ? 1.0 : k) * d;
      if (a != b) worst_ratio = std::max(worst_ratio, std::abs(a - b) / bound);
      ASSERT_LE(std::abs(a - b), bound) << "pixel " << p << " channel " << ch << ": whole " << a
                                        << ", streamed " << b << ", " << n[p] << " tetrahedra";
    }
  }
  const double display = compare_images(tone_map(at_tau), tone_map(streamed)).max_abs;
  std::printf("%zu pairs, %zu tets, %zu covered pixels, largest depth %.3g; worst difference %.3g "
              "of its bound; display against the frame drawn at tau: %.3g\n",
              pairs, tets, covered, largest, worst_ratio, display);
  EXPECT_LE(display, 1e-3);
  EXPECT_GT(covered, std::size_t(size * size / 10)) << "too little drawn to show anything";
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, StreamedRender,
    ::testing::Values(Case{3, Compositing::additive, false},   // two pairs, moments (2 pieces)
                      Case{4, Compositing::additive, false},   // colour in the shader
                      Case{3, Compositing::maximum, false},
                      Case{3, Compositing::additive, true}),   // the CPU reference
    [](const auto& info) {
      return std::to_string(info.param.steps) + "_steps_" + to_string(info.param.compositing) +
             (info.param.reference ? "_reference" : "_pt");
    });

}  // namespace
}  // namespace tviv::render
