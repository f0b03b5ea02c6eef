// The piecewise-linear colour map as a sum of clamped ramps (every stage that forms colours): the
// loop bound and the array indices are uniform, so llvmpipe runs it without per-lane branches or
// gathers (a search loop with an early return cost about a third of the fragment time).
uniform int u_knots;
uniform float u_knot_t[MAX_KNOTS];
uniform vec3 u_knot_c[MAX_KNOTS];
uniform float u_knot_inv[MAX_KNOTS];  // 1 / (t[i+1] - t[i])
vec3 colour_at(float t) {
  vec3 c = u_knot_c[0];
  for (int i = 0; i + 1 < u_knots; ++i)
    c += (u_knot_c[i + 1] - u_knot_c[i]) * clamp((t - u_knot_t[i]) * u_knot_inv[i], 0.0, 1.0);
  return c;
}
#if COVER
// The colour of a tetrahedron's t range [t_lo, t_hi] for the covering-triangle paths: the map as
// colour_a + colour_b t over it (MOMENTS 0: one piece of the map for tetrahedra of one step
// pair, so the colour integral is colour_a D + colour_b (integral of t dt ds)), or which of the
// pass's two pieces it lies in (MOMENTS 2: the renderer sends only tetrahedra within one of them,
// gl/moments.hpp, so mid t tells which).
uniform float u_piece_split;  // the knot between the pass's two pieces of the map
vec3 colour_a, colour_b;
float piece;
void colour_of_range(float t_lo, float t_hi) {
#if MOMENTS == 0
  vec3 c_lo = colour_at(t_lo), c_hi = colour_at(t_hi);
  colour_b = t_hi > t_lo ? (c_hi - c_lo) / (t_hi - t_lo) : vec3(0.0);
  colour_a = c_lo - colour_b * t_lo;
#elif MOMENTS == 2
  piece = 0.5 * (t_lo + t_hi) < u_piece_split ? 0.0 : 1.0;
#endif
}
#endif
