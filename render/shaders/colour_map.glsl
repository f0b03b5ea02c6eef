// The piecewise-linear colour map as a sum of clamped ramps (fragment and geometry shaders): the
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
