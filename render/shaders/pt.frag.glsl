// Fragment shader of every projected-tetrahedra program: the optical depth (and colour, or the
// colour map's moments) of the fragment's ray segment through its tetrahedron.
in float v_dz;
in vec2 v_t;
in vec2 v_dt;
in float v_product;
#if !GS
flat in uint v_tet;
#endif
flat in vec3 v_limits;
uniform float u_tau;
layout(location = 0) out vec4 o_depth;

// Optical depth of a segment of length len with t and dt linear from (t0, dt0) to (t1, dt1):
// alpha = tau len (dt0 + dt1) / 2. Colour: while the colour map c is linear over [t0, t1] (always
// for tetrahedra of one step pair), integral c(t) dt ds = c(t_w) integral dt ds, with t_w the
// dt-weighted mean of t along the segment, so one lookup is exact.
vec4 segment(float len, float t0, float t1, float dt0, float dt1) {
  float sum = dt0 + dt1;
  float tw = sum != 0.0 ? ((2.0 * dt0 + dt1) * t0 + (dt0 + 2.0 * dt1) * t1) / (3.0 * sum)
                        : 0.5 * (t0 + t1);
  return u_tau * len * 0.5 * sum * vec4(colour_at(tw), 1.0);
}

#if COVER_ORTHO
noperspective in vec3 v_entry;  // ray parameter at the planes of the faces the ray enters by
noperspective in vec3 v_exit;   // ... and leaves by (repeated faces where fewer than three)
noperspective in vec2 v_base;   // t and tau dt at ray parameter 0
flat in vec3 v_slope;           // d t / ds, d (tau dt) / ds along the ray, their product / 12
#endif
#if COVER_FACES
noperspective in vec4 v_face;   // ray parameter at the planes of the four faces
flat in vec4 v_rate;            // d lambda_i / ds along the rays: > 0 entry faces, < 0 exit faces
flat in vec4 v_t4;              // t at the vertices
flat in vec4 v_dt4;             // tau dt at the vertices (with the world length of a unit of s)
#endif
#if COVER_PERSP
noperspective in vec4 v_rate;   // d lambda_i / ds along the pixel's ray (affine in the pixel)
noperspective in vec2 v_rate_t; // d t / ds and d (tau dt) / ds along it
flat in vec4 v_eye_l;           // lambda_i at the eye
flat in vec2 v_eye_t;           // t and tau dt at the eye (the tetrahedron's linear functions)
#endif
#if COVER
#if MOMENTS == 0
flat in vec3 v_ca;              // the colour map over the tetrahedron's t: A + B t
flat in vec3 v_cb;
#elif MOMENTS == 2
flat in float v_piece;          // which linear piece of the colour map: 0 or 1
#endif
// D = tau integral dt ds, Dt = tau integral t dt ds: colour in the shader, or moments.
vec4 ray_output(float D, float Dt) {
#if MOMENTS == 0
  return vec4(v_ca * D + v_cb * Dt, D);
#elif MOMENTS == 1
  return vec4(D, Dt, 0.0, 0.0);
#else
  return vec4(D, Dt, D, Dt) * vec4(1.0 - v_piece, 1.0 - v_piece, v_piece, v_piece);
#endif
}
#endif
#if RAY_STORAGE
struct RayTet { vec4 row[4]; vec4 t; vec4 dt; };
layout(std430, binding = 0) readonly buffer Tets { RayTet tets[]; };
uniform vec3 u_eye;
uniform int u_ortho;
#endif
#if RAY_STORAGE || COVER_PERSP
uniform vec3 u_forward;
uniform vec3 u_right;   // screen x axis scaled to the half view width (ortho) or tan (persp)
uniform vec3 u_up;
uniform vec2 u_viewport;
#endif

void main() {
  // Interpolated attributes can overshoot on sliver triangles (the rasteriser snaps coverage
  // but extrapolates the attribute planes): clamp to the tetrahedron's own range.
#if INTERPOLATED_EXACT
  // (dt is signed: inverted 4-simplices carry negative dt that cancels overlaps.)
  o_depth = segment(clamp(v_dz, 0.0, v_limits.x), v_t.x, v_t.y,
                    clamp(v_dt.x, v_limits.y, v_limits.z), clamp(v_dt.y, v_limits.y, v_limits.z));
#elif COVER_ORTHO
  float s0 = max(max(v_entry.x, v_entry.y), v_entry.z);
  float s1 = min(min(v_exit.x, v_exit.y), v_exit.z);
  float len = max(s1 - s0, 0.0), mid = 0.5 * (s0 + s1);
  // D = tau integral dt ds and Dt = tau integral t dt ds over the segment: with t and dt linear
  // in s, D = len dt(mid) and Dt = len (t(mid) dt(mid) + t' dt' len^2 / 12).
  float D = len * (v_base.y + v_slope.y * mid);
  float Dt = D * (v_base.x + v_slope.x * mid) + len * len * len * v_slope.z;
  o_depth = ray_output(D, Dt);
#elif COVER_FACES
  // lambda_i = rate_i (s - face_i) along the ray (zero on face i), so the segment is [max over
  // the entry faces, min over the exit faces] and t, dt at its middle are the barycentric sums.
  vec4 f = v_face, b = v_rate;
  const float lo = -3.0e38, hi = 3.0e38;
  float s0 = max(max(b.x > 0.0 ? f.x : lo, b.y > 0.0 ? f.y : lo), max(b.z > 0.0 ? f.z : lo, b.w > 0.0 ? f.w : lo));
  float s1 = min(min(b.x < 0.0 ? f.x : hi, b.y < 0.0 ? f.y : hi), min(b.z < 0.0 ? f.z : hi, b.w < 0.0 ? f.w : hi));
  float len = max(s1 - s0, 0.0), mid = 0.5 * (s0 + s1);
  vec4 l = b * (mid - f);
  float D = len * dot(l, v_dt4);
  float Dt = D * dot(l, v_t4) + len * len * len * dot(b, v_t4) * dot(b, v_dt4) * (1.0 / 12.0);
  o_depth = ray_output(D, Dt);
#elif COVER_PERSP
  // The ray e + s d, d = forward + ndc.x right + ndc.y up (s in units of |d|): lambda_i =
  // a_i + s b_i with a_i at the eye (flat) and b_i affine in the pixel (interpolated).
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  float unit = length(u_forward + ndc.x * u_right + ndc.y * u_up);
  float s0 = -3.0e38, s1 = 3.0e38;
  for (int i = 0; i < 4; ++i) {
    float si = -v_eye_l[i] / v_rate[i];
    if (v_rate[i] > 0.0) s0 = max(s0, si);
    else if (v_rate[i] < 0.0) s1 = min(s1, si);
    else if (v_eye_l[i] < 0.0) s1 = -3.0e38;  // parallel to face i and outside it
  }
  bool hit = s1 > s0 && s0 > -1.0e38 && s1 < 1.0e38;
  float len = hit ? s1 - s0 : 0.0, mid = hit ? 0.5 * (s0 + s1) : 0.0;
  float D = unit * len * (v_eye_t.y + v_rate_t.y * mid);
  float Dt = D * (v_eye_t.x + v_rate_t.x * mid) +
             unit * len * len * len * v_rate_t.x * v_rate_t.y * (1.0 / 12.0);
  o_depth = ray_output(D, Dt);
#elif RAY_STORAGE
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec3 o, d;
  if (u_ortho == 1) {
    o = u_eye + ndc.x * u_right + ndc.y * u_up;
    d = u_forward;
  } else {
    o = u_eye;
    d = normalize(u_forward + ndc.x * u_right + ndc.y * u_up);
  }
  RayTet T = tets[v_tet];
  vec4 T_row[4] = T.row;
  vec4 T_t = T.t, T_dt = T.dt;
  vec4 a, b;
  for (int i = 0; i < 4; ++i) {
    a[i] = dot(T_row[i].xyz, o) + T_row[i].w;
    b[i] = dot(T_row[i].xyz, d);
  }
  float s0 = -3.0e38, s1 = 3.0e38;
  for (int i = 0; i < 4; ++i) {
    if (b[i] > 0.0) s0 = max(s0, -a[i] / b[i]);
    else if (b[i] < 0.0) s1 = min(s1, -a[i] / b[i]);
    else if (a[i] < 0.0) discard;
  }
  if (!(s1 > s0) || s0 < -1.0e38 || s1 > 1.0e38) discard;
  vec4 l0 = a + s0 * b, l1 = a + s1 * b;
  o_depth = segment(s1 - s0, dot(l0, T_t), dot(l1, T_t), dot(l0, T_dt), dot(l1, T_dt));
#else
#if CHEAP
  float p = clamp(v_product, u_tau * v_limits.x * min(v_limits.y, 0.0),
                  u_tau * v_limits.x * max(v_limits.z, 0.0));
#else
  float p = clamp(v_product, 0.0, u_tau * v_limits.x);
#endif
  o_depth = vec4(colour_at(0.5 * (v_t.x + v_t.y)) * p, p);
#endif
}
