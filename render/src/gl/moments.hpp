#pragma once
// Additive compositing is linear, and where the colour map is linear in t over a tetrahedron its
// colour integral is A D + B Dt, with D = tau integral dt ds and Dt = tau integral t dt ds. So
// instead of colour the framebuffer can accumulate the moments (D, Dt) of each linear piece of
// the map, two channels per piece, and the colour be formed once per pixel after readback
// (the resolve): one piece fits an RG32F target, two an RGBA32F one, and the shader needs no
// colour at all.
#include <vector>

#include "tviv/render/draw_list.hpp"
#include "tviv/render/image.hpp"

namespace tviv::render::gl {

// The number of pieces (0: not applicable, colour in the shader). Applicable when every volume
// has the same map, of 1 to 3 knots at increasing times, and every t lies within the knots
// (outside them the map is clamped, not linear).
int moment_pieces(const DrawList& list);

// Colour of piece j of the map as A_j + B_j t.
void piece_coefficients(const ColorMap& map, int piece, float a[3], float b[3]);

// The image from the read-back moments (`pieces` pairs per pixel, OpenGL's bottom-up rows):
// colour sum_j A_j D_j + B_j Dt_j, optical depth sum_j D_j.
void resolve_moments(const std::vector<float>& readback, int width, int height, int pieces,
                     const ColorMap& map, ImageF& image);

}  // namespace tviv::render::gl
