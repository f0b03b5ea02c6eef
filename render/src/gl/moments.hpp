#pragma once
// Additive compositing is linear, and where the colour map is linear in t over a tetrahedron its
// colour integral is A D + B Dt, with D = tau integral dt ds and Dt = tau integral t dt ds. So
// instead of colour the framebuffer can accumulate the moments (D, Dt) of each linear piece of
// the map, two channels per piece, and the colour be formed once per pixel after readback
// (the resolve): one piece fits an RG32F target, two an RGBA32F one, and the shader needs no
// colour at all.
//
// A map of K >= 2 knots at increasing times has K + 1 pieces over all of t: piece 0 is t <=
// times[0] (clamped: constant), piece j = [times[j-1], times[j]] (linear) for 0 < j < K, piece
// K is t >= times[K-1] (clamped). A map of one colour is one constant piece. A tetrahedron of one
// step pair lies within one piece of the paper's map (knots at the step times), so a streamed
// render (one pair per call) touches one piece whatever the map's knot count. A list over more
// pieces is drawn in passes of two pieces each; tetrahedra whose t range spans a knot (the map
// is not linear over them) go to a last pass with the colour in the shader, so that moments are
// used only where they are exact.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render::gl {

// The pieces of one colour map (see above).
class MapPieces {
 public:
  explicit MapPieces(const ColorMap& map) : map_(&map) {}
  int count() const;
  // The highest and the lowest piece whose closed interval holds t.
  int highest_holding(double t) const;
  int lowest_holding(double t) const;
  // The knot between pieces j and j + 1.
  double knot_after(int piece) const { return map_->times[std::size_t(piece)]; }
  // Colour of the piece as A + B t (B = 0 on the constant pieces).
  void coefficients(int piece, float a[3], float b[3]) const;

 private:
  const ColorMap* map_;
};

struct MomentPass {
  int first_piece = 0;
  int pieces = 0;          // 1 or 2 (moments), 0: colour in the shader
  float piece_split = 0;   // with 2 pieces: the knot between them (the shader's choice by mid t)
};

// How a list is drawn; no passes: moments do not apply (one draw with the colour in the shader).
struct MomentPlan {
  std::vector<MomentPass> passes;
  // Per volume, when the list needs more than one pass: its tetrahedra in pass order (stable)
  // and where each pass begins in it (passes.size() + 1 entries). Empty: one pass, mesh order.
  std::vector<std::vector<std::uint32_t>> order;
  std::vector<std::vector<std::size_t>> pass_begin;
  int moment_pieces() const;
  std::size_t pass_tets(std::size_t pass) const;  // over all volumes (needs order)
};

// Moments apply with additive compositing, no surfaces, list.colour_moments, and one map for
// every volume (1 colour, or >= 2 knots at strictly increasing times, one colour each).
MomentPlan plan_moments(const DrawList& list);

// Adds (or, first, writes) one pass's read-back target (OpenGL's bottom-up rows) to the image:
// moments resolved as colour sum_j A_j D_j + B_j Dt_j and optical depth sum_j D_j, or the RGBA
// of a colour-in-the-shader pass as it is.
void resolve_pass(const std::vector<float>& readback, int width, int height, const ColorMap& map,
                  const MomentPass& pass, bool first, ImageF& image);

}  // namespace tviv::render::gl
