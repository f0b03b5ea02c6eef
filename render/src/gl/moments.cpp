#include "gl/moments.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstring>

namespace tviv::render::gl {

namespace {

bool applicable_map(const ColorMap& map) {
  const std::size_t knots = map.colours.size();
  if (knots == 1) return true;
  if (knots == 0 || map.times.size() != knots) return false;
  for (std::size_t i = 0; i + 1 < knots; ++i)
    if (!(map.times[i] < map.times[i + 1])) return false;
  return true;
}

// Tetrahedra per chunk of the parallel counting sort (fixed, so the order is the same at any
// thread count; it is stable anyway).
constexpr std::size_t kSortChunk = std::size_t(1) << 15;

// Pieces accumulated per pass: 2 (RGBA32F), or 1 (RG32F: about 25 % less CPU time per frame
// but, one readback per piece, more wall time on this machine; bench/RESULTS.md, session 6).
constexpr int kPiecesPerPass = 2;

}  // namespace

int MapPieces::count() const {
  return map_->colours.size() == 1 ? 1 : int(map_->colours.size()) + 1;
}

int MapPieces::highest_holding(double t) const {
  if (map_->colours.size() == 1) return 0;
  return int(std::upper_bound(map_->times.begin(), map_->times.end(), t) - map_->times.begin());
}

int MapPieces::lowest_holding(double t) const {
  if (map_->colours.size() == 1) return 0;
  return int(std::lower_bound(map_->times.begin(), map_->times.end(), t) - map_->times.begin());
}

void MapPieces::coefficients(int piece, float a[3], float b[3]) const {
  const ColorMap& map = *map_;
  const std::size_t knots = map.colours.size();
  const bool clamped = knots == 1 || piece == 0 || piece == int(knots);
  for (int c = 0; c < 3; ++c) {
    if (clamped) {
      a[c] = map.colours[piece == 0 ? 0 : knots - 1][c], b[c] = 0;
      continue;
    }
    const std::size_t j = std::size_t(piece) - 1;
    const double t0 = map.times[j], t1 = map.times[j + 1];
    const double c0 = map.colours[j][c], c1 = map.colours[j + 1][c];
    const double slope = (c1 - c0) / (t1 - t0);
    a[c] = float(c0 - slope * t0), b[c] = float(slope);
  }
}

int MomentPlan::moment_pieces() const {
  int n = 0;
  for (std::size_t p = 0; p < passes.size(); ++p)
    if (order.empty() || pass_tets(p) > 0) n += passes[p].pieces;
  return n;
}

std::size_t MomentPlan::pass_tets(std::size_t pass) const {
  std::size_t n = 0;
  for (const auto& begin : pass_begin) n += begin[pass + 1] - begin[pass];
  return n;
}

MomentPlan plan_moments(const DrawList& list) {
  MomentPlan plan;
  if (!list.colour_moments || list.compositing != Compositing::additive ||
      !list.surfaces.empty() || list.volumes.empty())
    return plan;
  const ColorMap& map = list.volumes.front().colours;
  for (const VolumeItem& item : list.volumes)
    if (item.colours.times != map.times || item.colours.colours != map.colours) return plan;
  if (!applicable_map(map)) return plan;
  const MapPieces pieces(map);

  // The pieces the list's t range touches.
  double lo = 0, hi = 0;
  bool any = false;
  for (const VolumeItem& item : list.volumes) {
    const auto [l, h] = std::minmax_element(item.mesh->t.begin(), item.mesh->t.end());
    if (l == item.mesh->t.end()) continue;
    lo = any ? std::min(lo, *l) : *l;
    hi = any ? std::max(hi, *h) : *h;
    any = true;
  }
  int first = 0, last = 0;
  if (!any) {
    first = last = pieces.count() == 1 ? 0 : 1;  // nothing to draw: any one piece
  } else {
    first = pieces.highest_holding(lo), last = pieces.lowest_holding(hi);
    if (first > last) first = last;  // all of t on one knot
  }

  auto tet_piece = [&](const ThickTetMesh& mesh, std::size_t i) {  // -1: spans a knot
    const auto& tet = mesh.tets[i];
    double t_lo = mesh.t[tet[0]], t_hi = t_lo;
    for (int k = 1; k < 4; ++k) t_lo = std::min(t_lo, mesh.t[tet[k]]), t_hi = std::max(t_hi, mesh.t[tet[k]]);
    const int p = pieces.lowest_holding(t_hi);
    // (Below `first` only when all of the tetrahedron's t is the knot that starts piece first.)
    return pieces.highest_holding(t_lo) >= p ? std::max(p, first) : -1;
  };
  auto pass_for = [&](int first_piece, int count) {
    MomentPass pass{first_piece, count, 0.0f};
    if (count == 2) pass.piece_split = float(pieces.knot_after(first_piece));
    return pass;
  };

  if (last - first < kPiecesPerPass) {
    // One pass, unless a tetrahedron spans the knot between the two pieces.
    bool spans = false;
    if (last > first)
      for (const VolumeItem& item : list.volumes) {
        const ThickTetMesh& mesh = *item.mesh;
        std::atomic<bool> found{false};
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.tets.size(), kSortChunk),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            if (found.load(std::memory_order_relaxed)) return;
                            for (std::size_t i = r.begin(); i != r.end(); ++i)
                              if (tet_piece(mesh, i) < 0) {
                                found = true;
                                return;
                              }
                          });
        spans |= found.load();
      }
    if (!spans) {
      plan.passes.push_back(pass_for(first, last - first + 1));
      return plan;
    }
  }

  // Passes of two pieces from the first touched one, then the colour-in-the-shader pass.
  for (int j = first; j <= last; j += kPiecesPerPass)
    plan.passes.push_back(pass_for(j, std::min(kPiecesPerPass, last - j + 1)));
  const std::size_t shader_pass = plan.passes.size();
  plan.passes.push_back(MomentPass{});
  const std::size_t n_passes = plan.passes.size();
  plan.order.resize(list.volumes.size());
  plan.pass_begin.resize(list.volumes.size());
  for (std::size_t v = 0; v < list.volumes.size(); ++v) {
    const ThickTetMesh& mesh = *list.volumes[v].mesh;
    const std::size_t n = mesh.tets.size();
    std::vector<std::uint32_t> key(n);
    const std::size_t chunks = (n + kSortChunk - 1) / kSortChunk;
    std::vector<std::size_t> count(chunks * n_passes, 0);  // [chunk][pass]
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
      std::size_t* histogram = &count[c * n_passes];
      for (std::size_t i = c * kSortChunk; i < std::min(n, (c + 1) * kSortChunk); ++i) {
        const int p = tet_piece(mesh, i);
        key[i] = p < 0 ? std::uint32_t(shader_pass) : std::uint32_t((p - first) / kPiecesPerPass);
        ++histogram[key[i]];
      }
    });
    // Exclusive prefix over (pass, chunk): each chunk's start within each pass.
    std::vector<std::size_t>& begin = plan.pass_begin[v];
    begin.assign(n_passes + 1, 0);
    std::size_t at = 0;
    for (std::size_t p = 0; p < n_passes; ++p) {
      begin[p] = at;
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t k = count[c * n_passes + p];
        count[c * n_passes + p] = at;
        at += k;
      }
    }
    begin[n_passes] = at;
    std::vector<std::uint32_t>& order = plan.order[v];
    order.resize(n);
    tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
      std::size_t* next = &count[c * n_passes];
      for (std::size_t i = c * kSortChunk; i < std::min(n, (c + 1) * kSortChunk); ++i)
        order[next[key[i]]++] = std::uint32_t(i);
    });
  }
  return plan;
}

void resolve_pass(const std::vector<float>& readback, int width, int height, const ColorMap& map,
                  const MomentPass& pass, bool first, ImageF& image) {
  const int pieces = pass.pieces;
  const int channels = pieces == 1 ? 2 : 4;
  const std::size_t in_row = std::size_t(width) * channels, out_row = std::size_t(width) * 4;
  if (pieces == 0 && first) {
    for (int y = 0; y < height; ++y)  // OpenGL's row 0 is the bottom
      std::memcpy(&image.data[std::size_t(height - 1 - y) * out_row],
                  &readback[std::size_t(y) * in_row], out_row * sizeof(float));
    return;
  }
  float a[2][3], b[2][3];
  const MapPieces map_pieces(map);
  for (int j = 0; j < pieces; ++j) map_pieces.coefficients(pass.first_piece + j, a[j], b[j]);
  tbb::parallel_for(0, height, [&](int y) {
    const float* in = &readback[std::size_t(y) * in_row];
    float* out = &image.data[std::size_t(height - 1 - y) * out_row];
    for (int x = 0; x < width; ++x, in += channels, out += 4) {
      if (pieces == 0) {
        for (int c = 0; c < 4; ++c) out[c] += in[c];
        continue;
      }
      float D = 0, rgb[3] = {0, 0, 0};
      for (int j = 0; j < pieces; ++j) {
        const float m0 = in[2 * j], m1 = in[2 * j + 1];
        D += m0;
        for (int c = 0; c < 3; ++c) rgb[c] += a[j][c] * m0 + b[j][c] * m1;
      }
      if (first) {
        out[0] = rgb[0], out[1] = rgb[1], out[2] = rgb[2], out[3] = D;
      } else {
        out[0] += rgb[0], out[1] += rgb[1], out[2] += rgb[2], out[3] += D;
      }
    }
  });
}

}  // namespace tviv::render::gl
