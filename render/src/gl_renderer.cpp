#include "tviv/render/gl_renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

namespace tviv::render {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A point for the geometry-shader path (classification on the GPU side).
struct GsPoint {
  float x, y, z, t, dt;
};
static_assert(sizeof(GsPoint) == 20);

// One vertex of a PT triangle: position, dz, t and dt at the front and back points, and the
// tetrahedron's index in its batch (for the ray-intersection variant).
struct PtVertex {
  float x, y, z;
  float dz;
  float t_front, t_back;
  float dt_front, dt_back;
  float dt_min, dt_max;  // range of dt over the tetrahedron (clamps extrapolation on slivers)
  std::uint32_t tet;
};
static_assert(sizeof(PtVertex) == 44);

// Per tetrahedron for the ray variant: the affine maps p -> barycentric coordinate i (rows), and
// t and dt at the four vertices.
struct RayTet {
  float row[4][4];
  float t[4];
  float dt[4];
};
static_assert(sizeof(RayTet) == 96);

constexpr int kVerticesPerTet = 5;
constexpr int kIndicesPerTet = 12;
// Tetrahedra per draw call: llvmpipe rasterises one batch (after glFlush) while the next is
// classified and set up, and a batch's buffer ranges are never rewritten within a frame.
constexpr std::size_t kBatchTets = std::size_t(1) << 16;
constexpr int kMaxKnots = 16;

const char* kVertexShader = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_dz;
layout(location = 2) in vec2 a_t;
layout(location = 3) in vec2 a_dt;
layout(location = 4) in uint a_tet;
layout(location = 5) in vec2 a_dt_range;
uniform mat4 u_vp;
uniform float u_tau;
out float v_dz;
out vec2 v_t;
out vec2 v_dt;
out float v_product;
flat out uint v_tet;
flat out vec3 v_limits;  // dz max, dt min, dt max of the tetrahedron, from the thick vertex
void main() {
  gl_Position = u_vp * vec4(a_pos, 1.0);
  v_dz = a_dz;
  v_limits = vec3(a_dz, a_dt_range);
  v_t = a_t;
  v_dt = a_dt;
  v_tet = a_tet;
#if VARIANT == 1
  v_product = u_tau * a_dz * 0.5 * (a_dt.x + a_dt.y);
#else
  v_product = u_tau * a_dz;
#endif
}
)";

// The piecewise-linear colour map as a sum of clamped ramps (fragment and geometry shaders): the
// loop bound and the array indices are uniform, so llvmpipe runs it without per-lane branches or
// gathers (a search loop with an early return cost about a third of the fragment time).
const char* kColourMap = R"(
uniform int u_knots;
uniform float u_knot_t[16];
uniform vec3 u_knot_c[16];
uniform float u_knot_inv[16];  // 1 / (t[i+1] - t[i])
vec3 colour_at(float t) {
  vec3 c = u_knot_c[0];
  for (int i = 0; i + 1 < u_knots; ++i)
    c += (u_knot_c[i + 1] - u_knot_c[i]) * clamp((t - u_knot_t[i]) * u_knot_inv[i], 0.0, 1.0);
  return c;
}
)";

const char* kFragmentShader = R"(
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

#if VARIANT == 4
noperspective in vec3 v_entry;  // ray parameter at the planes of the faces the ray enters by
noperspective in vec3 v_exit;   // ... and leaves by (repeated faces where fewer than three)
noperspective in vec2 v_base;   // t and tau dt at ray parameter 0
flat in vec3 v_slope;           // d t / ds, d (tau dt) / ds along the ray, their product / 12
#endif
#if VARIANT == 5
noperspective in vec4 v_rate;   // d lambda_i / ds along the pixel's ray (affine in the pixel)
noperspective in vec2 v_rate_t; // d t / ds and d (tau dt) / ds along it
flat in vec4 v_eye_l;           // lambda_i at the eye
flat in vec2 v_eye_t;           // t and tau dt at the eye (the tetrahedron's linear functions)
#endif
#if VARIANT >= 4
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
#if VARIANT == 3
struct RayTet { vec4 row[4]; vec4 t; vec4 dt; };
layout(std430, binding = 0) readonly buffer Tets { RayTet tets[]; };
uniform vec3 u_eye;
uniform int u_ortho;
#endif
#if VARIANT == 3 || VARIANT == 5
uniform vec3 u_forward;
uniform vec3 u_right;   // screen x axis scaled to the half view width (ortho) or tan (persp)
uniform vec3 u_up;
uniform vec2 u_viewport;
#endif

void main() {
  // Interpolated attributes can overshoot on sliver triangles (the rasteriser snaps coverage
  // but extrapolates the attribute planes): clamp to the tetrahedron's own range.
#if VARIANT == 0
  // (dt is signed: inverted 4-simplices carry negative dt that cancels overlaps.)
  o_depth = segment(clamp(v_dz, 0.0, v_limits.x), v_t.x, v_t.y,
                    clamp(v_dt.x, v_limits.y, v_limits.z), clamp(v_dt.y, v_limits.y, v_limits.z));
#elif VARIANT == 4
  float s0 = max(max(v_entry.x, v_entry.y), v_entry.z);
  float s1 = min(min(v_exit.x, v_exit.y), v_exit.z);
  float len = max(s1 - s0, 0.0), mid = 0.5 * (s0 + s1);
  // D = tau integral dt ds and Dt = tau integral t dt ds over the segment: with t and dt linear
  // in s, D = len dt(mid) and Dt = len (t(mid) dt(mid) + t' dt' len^2 / 12).
  float D = len * (v_base.y + v_slope.y * mid);
  float Dt = D * (v_base.x + v_slope.x * mid) + len * len * len * v_slope.z;
  o_depth = ray_output(D, Dt);
#elif VARIANT == 5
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
#elif VARIANT == 3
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
#if VARIANT == 1
  float p = clamp(v_product, u_tau * v_limits.x * min(v_limits.y, 0.0),
                  u_tau * v_limits.x * max(v_limits.z, 0.0));
#else
  float p = clamp(v_product, 0.0, u_tau * v_limits.x);
#endif
  o_depth = vec4(colour_at(0.5 * (v_t.x + v_t.y)) * p, p);
#endif
}
)";


// Geometry-shader classification: the vertex shader only transforms; one lines_adjacency
// primitive (the tetrahedron's four vertices) is classified here, in float, and emitted as
// two triangle strips (4 triangles: A C T B | B D T A; 3 triangles: J K T L | L J T), or for the
// ray variants (4 orthographic, 5 perspective) as one triangle covering the silhouette.
const char* kGsVertexShader = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_t;
layout(location = 2) in float a_dt;
uniform mat4 u_vp;
out vec3 g_pos;
out float g_t;
out float g_dt;
void main() {
  gl_Position = u_vp * vec4(a_pos, 1.0);
  g_pos = a_pos;
  g_t = a_t;
  g_dt = a_dt;
}
)";

const char* kGeometryShader = R"(
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 8) out;
in vec3 g_pos[];
in float g_t[];
in float g_dt[];
uniform float u_tau;
out float v_dz;
out vec2 v_t;
out vec2 v_dt;
out float v_product;
flat out vec3 v_limits;
#if VARIANT == 4
uniform float u_dt_scale;  // tau x world length per unit of NDC depth along the rays
noperspective out vec3 v_entry;
noperspective out vec3 v_exit;
noperspective out vec2 v_base;
flat out vec3 v_slope;
vec4 z4, inv_b;
int entry_face[3], exit_face[3];
vec2 slope;
#endif
#if VARIANT == 5
uniform vec3 u_eye;
uniform vec3 u_forward;
noperspective out vec4 v_rate;
noperspective out vec2 v_rate_t;
flat out vec4 v_eye_l;
flat out vec2 v_eye_t;
vec4 rate[4], eye_l;
vec2 rate_t[4], eye_t;
#endif
#if VARIANT >= 4
#if MOMENTS == 0
flat out vec3 v_ca;
flat out vec3 v_cb;
#elif MOMENTS == 2
flat out float v_piece;
#endif
float piece;
vec3 colour_a, colour_b;
// The colour of the tetrahedron's t range: A + B t, or which piece of the map it lies in.
void colour_of(vec4 t4) {
  float t_lo = min(min(t4.x, t4.y), min(t4.z, t4.w)), t_hi = max(max(t4.x, t4.y), max(t4.z, t4.w));
#if MOMENTS == 0
  // The colour map as A + B t over the tetrahedron's range of t (one piece of it for
  // tetrahedra of one step pair): the colour integral is then A D + B (integral of t dt ds).
  vec3 c_lo = colour_at(t_lo), c_hi = colour_at(t_hi);
  colour_b = t_hi > t_lo ? (c_hi - c_lo) / (t_hi - t_lo) : vec3(0.0);
  colour_a = c_lo - colour_b * t_lo;
#elif MOMENTS == 2
  piece = 0.5 * (t_lo + t_hi) < u_knot_t[1] ? 0.0 : 1.0;
#endif
}
#endif

vec3 limits;

float product_of(float dz, vec2 dt) {
#if VARIANT == 1
  return u_tau * dz * 0.5 * (dt.x + dt.y);
#else
  return u_tau * dz;
#endif
}

void emit(vec4 pos, float dz, vec2 t, vec2 dt) {
  gl_Position = pos;
  v_dz = dz;
  v_t = t;
  v_dt = dt;
  v_product = product_of(dz, dt);
  v_limits = limits;
  EmitVertex();
}
#if VARIANT >= 4
// Every interpolated output is affine in the screen position (noperspective), so the values at
// a point P + k (X - P) of the screen are those extrapolated from the vertices P and X. Positions
// are NDC with w = 1, and extrapolated corners keep P's depth (inside the clip volume).
struct Corner { vec4 pos; vec4 v4; vec2 v2; };
Corner corner(int k) {
  Corner r;
  r.pos = vec4(gl_in[k].gl_Position.xyz / gl_in[k].gl_Position.w, 1.0);
#if VARIANT == 4
  r.v4 = vec4(z4[k]);
  r.v4[k] -= inv_b[k];
  r.v2 = vec2(g_t[k], u_dt_scale * g_dt[k]) - z4[k] * slope;
#else
  r.v4 = rate[k];
  r.v2 = rate_t[k];
#endif
  return r;
}
Corner extrapolate(Corner p, Corner x, float k) {
  return Corner(vec4(p.pos.xy + k * (x.pos.xy - p.pos.xy), p.pos.zw), p.v4 + k * (x.v4 - p.v4),
                p.v2 + k * (x.v2 - p.v2));
}
void put(Corner r) {
  gl_Position = r.pos;
#if VARIANT == 4
  vec4 c = r.v4;
  v_entry = vec3(c[entry_face[0]], c[entry_face[1]], c[entry_face[2]]);
  v_exit = vec3(c[exit_face[0]], c[exit_face[1]], c[exit_face[2]]);
  v_base = r.v2;
  v_slope = vec3(slope, slope.x * slope.y * (1.0 / 12.0));
#else
  v_rate = r.v4;
  v_rate_t = r.v2;
  v_eye_l = eye_l;
  v_eye_t = eye_t;
#endif
#if MOMENTS == 0
  v_ca = colour_a;
  v_cb = colour_b;
#elif MOMENTS == 2
  v_piece = piece;
#endif
  EmitVertex();
}
void rim(int k) { put(corner(k)); }
#else
void rim(int k) { emit(gl_in[k].gl_Position, 0.0, vec2(g_t[k]), vec2(g_dt[k])); }
#endif

float orient2(vec2 a, vec2 b, vec2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }


void main() {
  vec2 s[4];
  float w[4];
  for (int i = 0; i < 4; ++i) {
    w[i] = gl_in[i].gl_Position.w;
    if (!(w[i] > 0.0)) return;  // a vertex behind the eye: not drawn
    s[i] = gl_in[i].gl_Position.xy / w[i];
  }
#if VARIANT == 5
  {
    // Barycentric coordinates of the tetrahedron: (lambda_1..3) = inv (p - o), lambda_0 = 1 -
    // their sum. At the eye they are a_i; along the ray through vertex k's pixel, d_k = (p_k -
    // eye) / its depth, they change at the rate inv d_k, affine in the pixel like d itself.
    vec3 o = g_pos[0];
    mat3 m = mat3(g_pos[1] - o, g_pos[2] - o, g_pos[3] - o);
    if (determinant(m) == 0.0) return;  // flat: no ray has length inside it
    mat3 inv = inverse(m);
    vec3 l = inv * (u_eye - o);
    eye_l = vec4(1.0 - l.x - l.y - l.z, l);
    vec4 t4 = vec4(g_t[0], g_t[1], g_t[2], g_t[3]);
    vec4 dt4 = u_tau * vec4(g_dt[0], g_dt[1], g_dt[2], g_dt[3]);
    eye_t = vec2(dot(eye_l, t4), dot(eye_l, dt4));
    for (int k = 0; k < 4; ++k) {
      vec3 d = g_pos[k] - u_eye;
      vec3 q = inv * (d / dot(d, u_forward));
      rate[k] = vec4(-(q.x + q.y + q.z), q);
      rate_t[k] = vec2(dot(rate[k], t4), dot(rate[k], dt4));
    }
    colour_of(t4);
  }
#endif
  float dt_min = min(min(g_dt[0], g_dt[1]), min(g_dt[2], g_dt[3]));
  float dt_max = max(max(g_dt[0], g_dt[1]), max(g_dt[2], g_dt[3]));
  // The affine dependence of the screen points (see classify_tet on the CPU): one set of four
  // determinants decides everything, so the decisions agree with each other.
  float mu[4];
  mu[0] = orient2(s[1], s[2], s[3]);
  mu[1] = -orient2(s[0], s[2], s[3]);
  mu[2] = orient2(s[0], s[1], s[3]);
  mu[3] = -orient2(s[0], s[1], s[2]);
  int n_pos = 0, n_neg = 0;
  for (int q = 0; q < 4; ++q) {
    n_pos += mu[q] > 0.0 ? 1 : 0;
    n_neg += mu[q] < 0.0 ? 1 : 0;
  }
#if VARIANT == 4
  {
    // Ray parameter: NDC depth, affine along every (parallel) ray. Along a ray at a fixed
    // screen point the barycentric coordinates change by d lambda with sum d lambda_i = 0,
    // sum d lambda_i s_i = 0 and sum d lambda_i z_i = dz: so d lambda is proportional to the
    // affine dependence mu, and d lambda_i / dz = mu_i / sum_k mu_k (z_k - z_0). The same four
    // numbers that classify the silhouette decide the entry and exit faces.
    float z0 = gl_in[0].gl_Position.z;
    float depth = 0.0;
    for (int k = 0; k < 4; ++k) {
      z4[k] = gl_in[k].gl_Position.z - z0;
      depth += mu[k] * z4[k];
    }
    if (depth == 0.0) return;  // flat: no ray has length inside it
    vec4 b = vec4(mu[0], mu[1], mu[2], mu[3]) / depth;
    int n_entry = 0, n_exit = 0;
    for (int k = 0; k < 4; ++k) {
      inv_b[k] = b[k] != 0.0 ? depth / mu[k] : 0.0;
      if (b[k] > 0.0 && n_entry < 3) entry_face[n_entry++] = k;
      if (b[k] < 0.0 && n_exit < 3) exit_face[n_exit++] = k;
    }
    if (n_entry == 0 || n_exit == 0) return;
    for (int k = n_entry; k < 3; ++k) entry_face[k] = entry_face[0];
    for (int k = n_exit; k < 3; ++k) exit_face[k] = exit_face[0];
    vec4 t4 = vec4(g_t[0], g_t[1], g_t[2], g_t[3]);
    // dt carries tau and the world length of a unit of NDC depth, so that D comes out in the
    // optical depth's own units.
    slope = vec2(dot(b, t4), u_dt_scale * dot(b, vec4(g_dt[0], g_dt[1], g_dt[2], g_dt[3])));
    colour_of(t4);
  }
#endif
#if VARIANT >= 4
  // The fragment shader intersects its own ray with the tetrahedron, so only the silhouette is
  // covered, by one triangle: the others' triangle when one vertex is inside it, else a triangle
  // around the quadrilateral.
  if (n_pos == 1 || n_neg == 1) {
    float sgn = n_pos == 1 ? 1.0 : -1.0;
    int i = 0;
    while (!(sgn * mu[i] > 0.0)) ++i;
    rim((i + 1) & 3); rim((i + 2) & 3); rim((i + 3) & 3);
    EndPrimitive();
  } else if (n_pos == 2 && n_neg == 2) {
    int a = -1, b = -1, c = -1, d = -1;
    for (int q = 0; q < 4; ++q) {
      if (mu[q] > 0.0) { if (a < 0) a = q; else b = q; }
      else { if (c < 0) c = q; else d = q; }
    }
    // One triangle covers the quadrilateral a c b d: its apex P is an end of one diagonal, its
    // other corners lie on the rays from P through the ends X, Y of the other diagonal, scaled
    // by k so that their edge (parallel to X Y) passes through the fourth vertex. |mu_q| is twice
    // the area of the triangle of the other three vertices, so k = 1 + |mu_P| / |mu_Q| with P
    // the end of smaller |mu|, and the triangle has k times the quadrilateral's area. Its pixels
    // outside the silhouette get an empty ray segment (entry after exit) and add nothing: one
    // triangle with up to k - 1 more fragments instead of two triangles, because llvmpipe's
    // per-triangle work costs more than the extra fragments (bench/RESULTS.md, Rendering).
    float ra = abs(mu[a]), rb = abs(mu[b]), rc = abs(mu[c]), rd = abs(mu[d]);
    float r1 = min(ra, rb) / max(ra, rb), r2 = min(rc, rd) / max(rc, rd);
    int P, X, Y;
    float k;
    if (r1 <= r2) { P = ra <= rb ? a : b; X = c; Y = d; k = 1.0 + r1; }
    else { P = rc <= rd ? c : d; X = a; Y = b; k = 1.0 + r2; }
    Corner cp = corner(P);
    put(cp); put(extrapolate(cp, corner(X), k)); put(extrapolate(cp, corner(Y), k));
    EndPrimitive();
  }
  return;
#endif
  if (n_pos == 1 || n_neg == 1) {
    float sgn = n_pos == 1 ? 1.0 : -1.0;
    int i = 0;
    while (!(sgn * mu[i] > 0.0)) ++i;
    int j = (i + 1) & 3, k = (i + 2) & 3, l = (i + 3) & 3;
    float lj = max(0.0, -sgn * mu[j]) / w[j], lk = max(0.0, -sgn * mu[k]) / w[k],
          ll = max(0.0, -sgn * mu[l]) / w[l];
    float total = lj + lk + ll;
    lj /= total; lk /= total; ll /= total;
    vec3 back = lj * g_pos[j] + lk * g_pos[k] + ll * g_pos[l];
    float dz = length(back - g_pos[i]);
    limits = vec3(dz, dt_min, dt_max);
    vec2 t = vec2(g_t[i], lj * g_t[j] + lk * g_t[k] + ll * g_t[l]);
    vec2 dt = vec2(g_dt[i], lj * g_dt[j] + lk * g_dt[k] + ll * g_dt[l]);
    vec4 T = gl_in[i].gl_Position;
    rim(j); rim(k); emit(T, dz, t, dt); rim(l);
    EndPrimitive();
    rim(l); rim(j); emit(T, dz, t, dt);
    EndPrimitive();
  } else if (n_pos == 2 && n_neg == 2) {
    int a = -1, b = -1, c = -1, d = -1;
    for (int q = 0; q < 4; ++q) {
      if (mu[q] > 0.0) { if (a < 0) a = q; else b = q; }
      else { if (c < 0) c = q; else d = q; }
    }
    float sig = mu[b] / (mu[a] + mu[b]), nu = mu[d] / (mu[c] + mu[d]);
    float u = sig * w[a] / ((1.0 - sig) * w[b] + sig * w[a]);
    float v = nu * w[c] / ((1.0 - nu) * w[d] + nu * w[c]);
    vec3 P = mix(g_pos[a], g_pos[b], u), Q = mix(g_pos[c], g_pos[d], v);
    float dz = length(P - Q);
    limits = vec3(dz, dt_min, dt_max);
    vec2 t = vec2(mix(g_t[a], g_t[b], u), mix(g_t[c], g_t[d], v));
    vec2 dt = vec2(mix(g_dt[a], g_dt[b], u), mix(g_dt[c], g_dt[d], v));
    vec4 T = mix(gl_in[a].gl_Position, gl_in[b].gl_Position, u);
    rim(a); rim(c); emit(T, dz, t, dt); rim(b);
    EndPrimitive();
    rim(b); rim(d); emit(T, dz, t, dt); rim(a);
    EndPrimitive();
  }
  // Otherwise the projection has zero area: nothing to draw.
}
)";

const char* kSurfaceVertexShader = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_weight;
uniform mat4 u_vp;
out float v_weight;
void main() { gl_Position = u_vp * vec4(a_pos, 1.0); v_weight = a_weight; }
)";
const char* kSurfaceFragmentShader = R"(
in float v_weight;
uniform vec3 u_colour;
layout(location = 0) out vec4 o_depth;
void main() { o_depth = vec4(u_colour * v_weight, v_weight); }
)";

GLuint compile(GLenum type, const std::string& source) {
  GLuint s = glCreateShader(type);
  const char* src = source.c_str();
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compile failed: ") + log);
  }
  return s;
}

GLuint link(const std::string& vs, const std::string& gs, const std::string& fs) {
  GLuint p = glCreateProgram();
  GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  GLuint g = gs.empty() ? 0 : compile(GL_GEOMETRY_SHADER, gs);
  glAttachShader(p, v);
  if (g) glAttachShader(p, g);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  if (g) glDeleteShader(g);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  return p;
}

// moments: 0 = colour in the shader (RGBA), 1 or 2 = that many linear pieces of the colour map as
// moment pairs (see Impl::programs).
std::string with_header(int variant, bool gs, const char* body, int moments = 0) {
  return "#version 430 core\n#define VARIANT " + std::to_string(variant) + "\n#define GS " +
         (gs ? "1" : "0") + "\n#define MOMENTS " + std::to_string(moments) + "\n" + kColourMap + body;
}

// A mesh point relative to the frame's centre, in double: only such differences are converted to
// float. Mesh points are relative to the mesh's origin (meshes.hpp); `shift` = origin - centre is
// formed first (mesh_shift), so a mesh far from (0, 0, 0) keeps its points' precision. With origin
// 0 this is q - centre, bit for bit.
glm::dvec3 relative_to(const std::array<double, 3>& q, const glm::dvec3& shift) {
  return glm::dvec3(q[0] + shift.x, q[1] + shift.y, q[2] + shift.z);
}

template <class Mesh>
glm::dvec3 mesh_shift(const Mesh& mesh, const glm::dvec3& centre) {
  return glm::dvec3(mesh.origin[0] - centre.x, mesh.origin[1] - centre.y, mesh.origin[2] - centre.z);
}

double orient2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

void put(PtVertex& v, const glm::dvec3& p, double dz, double tf, double tb, double dtf, double dtb,
         double dt_min, double dt_max, std::uint32_t tet) {
  v = PtVertex{float(p.x), float(p.y), float(p.z), float(dz), float(tf), float(tb),
               float(dtf), float(dtb), float(dt_min), float(dt_max), tet};
}

// Shirley-Tuchman classification of one tetrahedron. Writes 5 vertices (slot 0 = the thick
// vertex) and 12 indices (unused triangles degenerate). Returns the number of real triangles.
// `local` is the tetrahedron's index within its mesh (the ray variant's storage buffer range is
// bound per mesh), `global` its index in the frame's buffers (for the vertex indices).
// Positions are taken relative to the frame's centre (in double; shift = mesh_shift) and `vp` is
// the camera's view-projection in those coordinates (see render()).
int classify_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
                 const glm::dmat4& vp, std::uint32_t local, std::uint32_t global, PtVertex* verts,
                 std::uint32_t* idx) {
  const auto& tet = mesh.tets[tet_index];
  glm::dvec3 p[4];
  glm::dvec2 s[4];
  double w[4], t[4], dt[4];
  for (int i = 0; i < 4; ++i) {
    p[i] = relative_to(mesh.points[tet[i]], shift);
    const glm::dvec4 c = vp * glm::dvec4(p[i], 1.0);
    w[i] = c.w;
    s[i] = glm::dvec2(c.x, c.y) / c.w;
    t[i] = mesh.t[tet[i]];
    dt[i] = mesh.dt[tet[i]];
  }
  const std::uint32_t base = global * kVerticesPerTet;
  auto degenerate_from = [&](int first_triangle) {
    for (int k = first_triangle * 3; k < kIndicesPerTet; ++k) idx[k] = base;
  };
  bool behind = false;
  for (double wi : w) behind |= !(wi > 0.0);
  if (behind) {  // a vertex behind the eye: not drawn (cameras from fit_camera never do this)
    std::memset(verts, 0, sizeof(PtVertex) * kVerticesPerTet);
    degenerate_from(0);
    return 0;
  }
  const double dt_min = std::min({dt[0], dt[1], dt[2], dt[3]});
  const double dt_max = std::max({dt[0], dt[1], dt[2], dt[3]});
  for (int i = 0; i < 4; ++i)
    put(verts[i + 1], p[i], 0.0, t[i], t[i], dt[i], dt[i], dt_min, dt_max, local);

  // The affine dependence of the four screen points, sum mu_i (s_i, 1) = 0, from one set of four
  // orientation determinants: its sign pattern is the Shirley-Tuchman class, and because every
  // decision reads the same four numbers the decisions are consistent with each other.
  const double mu[4] = {orient2(s[1], s[2], s[3]), -orient2(s[0], s[2], s[3]),
                        orient2(s[0], s[1], s[3]), -orient2(s[0], s[1], s[2])};
  int n_pos = 0, n_neg = 0;
  for (double m : mu) n_pos += m > 0, n_neg += m < 0;
  if (n_pos == 1 || n_neg == 1) {
    // One vertex i inside (or on) the triangle of the other three: 3 triangles around it.
    const double sign = n_pos == 1 ? 1.0 : -1.0;
    int i = 0;
    while (!(sign * mu[i] > 0)) ++i;
    const int j = (i + 1) % 4, k = (i + 2) % 4, l = (i + 3) % 4;
    // Screen barycentrics of s_i in (s_j, s_k, s_l) are -mu_j / mu_i; world barycentrics on the
    // face divide by w (perspective-correct).
    double lj = std::max(0.0, -sign * mu[j]) / w[j], lk = std::max(0.0, -sign * mu[k]) / w[k],
           ll = std::max(0.0, -sign * mu[l]) / w[l];
    const double sum = lj + lk + ll;
    lj /= sum, lk /= sum, ll /= sum;
    const glm::dvec3 back = lj * p[j] + lk * p[k] + ll * p[l];
    put(verts[0], p[i], glm::length(back - p[i]), t[i], lj * t[j] + lk * t[k] + ll * t[l], dt[i],
        lj * dt[j] + lk * dt[k] + ll * dt[l], dt_min, dt_max, local);
    const std::uint32_t T = base, J = base + 1 + j, K = base + 1 + k, L = base + 1 + l;
    const std::uint32_t tri[9] = {T, J, K, T, K, L, T, L, J};
    std::copy(tri, tri + 9, idx);
    degenerate_from(3);
    return 3;
  }
  if (n_pos == 2 && n_neg == 2) {
    // The diagonals (a, b) (positive) and (c, d) (negative) of the quadrilateral silhouette
    // cross at (mu_a s_a + mu_b s_b) / (mu_a + mu_b): 4 triangles around the crossing.
    int a = -1, b = -1, c = -1, d = -1;
    for (int q = 0; q < 4; ++q) {
      if (mu[q] > 0) (a < 0 ? a : b) = q;
      else (c < 0 ? c : d) = q;
    }
    const double sig = mu[b] / (mu[a] + mu[b]), nu = mu[d] / (mu[c] + mu[d]);  // screen params
    const double u = sig * w[a] / ((1 - sig) * w[b] + sig * w[a]);
    const double v = nu * w[c] / ((1 - nu) * w[d] + nu * w[c]);
    const glm::dvec3 P = (1 - u) * p[a] + u * p[b], Q = (1 - v) * p[c] + v * p[d];
    put(verts[0], P, glm::length(P - Q), (1 - u) * t[a] + u * t[b], (1 - v) * t[c] + v * t[d],
        (1 - u) * dt[a] + u * dt[b], (1 - v) * dt[c] + v * dt[d], dt_min, dt_max, local);
    const std::uint32_t T = base, A = base + 1 + a, B = base + 1 + b, C = base + 1 + c,
                        D = base + 1 + d;
    const std::uint32_t tri[12] = {T, A, C, T, C, B, T, B, D, T, D, A};
    std::copy(tri, tri + 12, idx);
    return 4;
  }
  // Screen projection of zero area: nothing to draw.
  verts[0] = verts[1];
  degenerate_from(0);
  return 0;
}

// Barycentric rows of one tetrahedron (double, then float) for the ray variant, as functions of
// the position relative to the frame's centre (shift = mesh_shift).
void ray_tet(const ThickTetMesh& mesh, std::size_t tet_index, const glm::dvec3& shift,
             RayTet& out) {
  const auto& tet = mesh.tets[tet_index];
  glm::dvec3 v[4];
  for (int i = 0; i < 4; ++i) {
    v[i] = relative_to(mesh.points[tet[i]], shift);
    out.t[i] = float(mesh.t[tet[i]]);
    out.dt[i] = float(mesh.dt[tet[i]]);
  }
  const glm::dmat3 m(v[1] - v[0], v[2] - v[0], v[3] - v[0]);
  const double det = glm::determinant(m);
  if (det == 0.0) {  // flat tetrahedron: no ray has length inside it; make every ray miss
    for (auto& r : out.row) r[0] = r[1] = r[2] = 0, r[3] = -1;
    return;
  }
  const glm::dmat3 inv = glm::inverse(m);  // inv * (p - v0) = (l1, l2, l3)
  double sum_row[3] = {0, 0, 0}, sum_w = 0;
  for (int i = 1; i < 4; ++i) {
    const glm::dvec3 row(inv[0][i - 1], inv[1][i - 1], inv[2][i - 1]);
    const double wv = -glm::dot(row, v[0]);
    out.row[i][0] = float(row.x), out.row[i][1] = float(row.y), out.row[i][2] = float(row.z);
    out.row[i][3] = float(wv);
    sum_row[0] += row.x, sum_row[1] += row.y, sum_row[2] += row.z, sum_w += wv;
  }
  out.row[0][0] = float(-sum_row[0]), out.row[0][1] = float(-sum_row[1]);
  out.row[0][2] = float(-sum_row[2]), out.row[0][3] = float(1.0 - sum_w);
}


// A buffer allocated once with immutable storage and mapped persistently (write-only, coherent):
// no glBufferData / glMapBufferRange per frame, which on llvmpipe waited for the rasteriser.
// Grows (reallocates) only when a frame needs more than its capacity.
struct PersistentBuffer {
  GLuint id = 0;
  std::size_t capacity = 0;
  void* data = nullptr;

  // Returns true when the buffer object changed (bindings must be renewed).
  bool reserve(std::size_t bytes) {
    if (bytes <= capacity && id) return false;
    release();
    capacity = std::max<std::size_t>(bytes + bytes / 2, 1 << 16);
    const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
    // (libOSMesa exports no direct-state-access entry points: bind to a scratch target.)
    glGenBuffers(1, &id);
    glBindBuffer(GL_COPY_WRITE_BUFFER, id);
    glBufferStorage(GL_COPY_WRITE_BUFFER, GLsizeiptr(capacity), nullptr, flags);
    data = glMapBufferRange(GL_COPY_WRITE_BUFFER, 0, GLsizeiptr(capacity), flags);
    if (!data) throw std::runtime_error("glMapNamedBufferRange (persistent) failed");
    return true;
  }
  void release() {
    if (!id) return;
    glBindBuffer(GL_COPY_WRITE_BUFFER, id);
    glUnmapBuffer(GL_COPY_WRITE_BUFFER);
    glDeleteBuffers(1, &id);
    id = 0;
    capacity = 0;
    data = nullptr;
  }
  template <class T> T* as() const { return static_cast<T*>(data); }
};

// Additive compositing is linear, and where the colour map is linear in t over a tetrahedron its
// colour integral is A D + B Dt, with D = tau integral dt ds and Dt = tau integral t dt ds. So
// instead of colour the framebuffer can accumulate the moments (D, Dt) of each linear piece of
// the map, two channels per piece, and the colour be formed once per pixel after readback: one
// piece fits an RG32F target, two an RGBA32F one, and the shader needs no colour at all. Returns
// the number of pieces (0: not applicable, colour in the shader). Applicable when every volume
// has the same map, of 1 to 3 knots at increasing times, and every t lies within the knots
// (outside them the map is clamped, not linear).
int moment_pieces(const DrawList& list) {
  if (list.compositing != Compositing::additive || !list.surfaces.empty() || list.volumes.empty())
    return 0;
  const ColorMap& map = list.volumes.front().colours;
  for (const VolumeItem& item : list.volumes)
    if (item.colours.times != map.times || item.colours.colours != map.colours) return 0;
  const std::size_t knots = map.colours.size();
  if (knots == 1) return 1;  // constant colour
  if (knots > 3 || map.times.size() != knots) return 0;
  for (std::size_t i = 0; i + 1 < knots; ++i)
    if (!(map.times[i] < map.times[i + 1])) return 0;
  for (const VolumeItem& item : list.volumes) {
    const auto [lo, hi] = std::minmax_element(item.mesh->t.begin(), item.mesh->t.end());
    if (lo != item.mesh->t.end() && (*lo < map.times.front() || *hi > map.times.back())) return 0;
  }
  return int(knots) - 1;
}

// Colour of piece j of the map as A_j + B_j t.
void piece_coefficients(const ColorMap& map, int piece, float a[3], float b[3]) {
  for (int c = 0; c < 3; ++c) {
    if (map.colours.size() == 1) {
      a[c] = map.colours[0][c], b[c] = 0;
      continue;
    }
    const double t0 = map.times[piece], t1 = map.times[piece + 1];
    const double c0 = map.colours[piece][c], c1 = map.colours[piece + 1][c];
    const double slope = (c1 - c0) / (t1 - t0);
    a[c] = float(c0 - slope * t0), b[c] = float(slope);
  }
}

}  // namespace

struct GlRenderer::Impl {
  OSMesaContext context = nullptr;
  unsigned char dummy[4 * 4 * 4] = {};
  GlInfo info;
  int width = 0, height = 0;
  // [0]: RGBA32F (colour in the shader, or two pieces of moments), [1]: RG32F (one piece).
  GLuint fbo[2] = {0, 0}, colour_rb[2] = {0, 0};
  // [classification][variant]: variant exact (interpolated), cheap, plain, exact (ray; CPU
  // classification only, from a storage buffer).
  GLuint programs[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
  // The ray variant on the geometry-shader path, orthographic and perspective cameras, by
  // moments (0, 1, 2 pieces).
  GLuint ortho_ray[3] = {0, 0, 0}, persp_ray[3] = {0, 0, 0};
  GLuint surface_program = 0;
  GLuint vao = 0, gs_vao = 0, surface_vao = 0, surface_vbo = 0;
  PersistentBuffer vbo, ebo, ssbo, gs_vbo, gs_ebo;
  std::vector<float> readback;

  void make_current() {
    if (!OSMesaMakeCurrent(context, dummy, GL_UNSIGNED_BYTE, 4, 4))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

  void delete_framebuffers() {
    glDeleteFramebuffers(2, fbo);
    glDeleteRenderbuffers(2, colour_rb);
    fbo[0] = fbo[1] = colour_rb[0] = colour_rb[1] = 0;
  }
  void make_framebuffers() {
    delete_framebuffers();
    glGenFramebuffers(2, fbo);
    glGenRenderbuffers(2, colour_rb);
    const GLenum formats[2] = {GL_RGBA32F, GL_RG32F};
    for (int i = 0; i < 2; ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, colour_rb[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo[i]);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb[i]);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error(i == 0 ? "RGBA32F framebuffer incomplete" : "RG32F framebuffer incomplete");
    }
  }

  void reserve_cpu(std::size_t tets, bool ray) {
    glBindVertexArray(vao);
    if (vbo.reserve(tets * kVerticesPerTet * sizeof(PtVertex)))
      glBindVertexBuffer(0, vbo.id, 0, sizeof(PtVertex));
    if (ebo.reserve(tets * kIndicesPerTet * sizeof(std::uint32_t)))
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo.id);
    if (ray) ssbo.reserve(tets * sizeof(RayTet));
  }
  void reserve_gs(std::size_t points, std::size_t tets) {
    glBindVertexArray(gs_vao);
    if (gs_vbo.reserve(points * sizeof(GsPoint)))
      glBindVertexBuffer(0, gs_vbo.id, 0, sizeof(GsPoint));
    if (gs_ebo.reserve(tets * 4 * sizeof(std::uint32_t)))
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gs_ebo.id);
  }
};

GlRenderer::GlRenderer(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw std::invalid_argument("GlRenderer: image size out of range");
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
  impl_->make_current();
  auto str = [](GLenum e) {
    const auto* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  impl_->info = {str(GL_VERSION), str(GL_RENDERER), str(GL_SHADING_LANGUAGE_VERSION)};
  impl_->width = width;
  impl_->height = height;
  impl_->make_framebuffers();
  for (int m = 0; m < 3; ++m)
    for (int v : {4, 5})
      (v == 4 ? impl_->ortho_ray : impl_->persp_ray)[m] =
          link(with_header(v, true, kGsVertexShader), with_header(v, true, kGeometryShader, m),
               with_header(v, true, kFragmentShader, m));
  for (int v = 0; v < 4; ++v) {
    impl_->programs[0][v] = link(with_header(v, false, kVertexShader), "",
                                 with_header(v, false, kFragmentShader));
    if (v != 3)
      impl_->programs[1][v] =
          link(with_header(v, true, kGsVertexShader), with_header(v, true, kGeometryShader),
               with_header(v, true, kFragmentShader));
  }
  impl_->surface_program = link(with_header(0, false, kSurfaceVertexShader), "",
                                with_header(0, false, kSurfaceFragmentShader));

  // CPU path: PT triangles with their attributes (binding 0).
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  impl_->vao = vao;
  auto attrib = [&](GLuint a, int n, GLenum type, std::size_t offset) {  // on the bound VAO
    if (type == GL_FLOAT) glVertexAttribFormat(a, n, GL_FLOAT, GL_FALSE, GLuint(offset));
    else glVertexAttribIFormat(a, n, type, GLuint(offset));
    glVertexAttribBinding(a, 0);
    glEnableVertexAttribArray(a);
  };
  attrib(0, 3, GL_FLOAT, offsetof(PtVertex, x));
  attrib(1, 1, GL_FLOAT, offsetof(PtVertex, dz));
  attrib(2, 2, GL_FLOAT, offsetof(PtVertex, t_front));
  attrib(3, 2, GL_FLOAT, offsetof(PtVertex, dt_front));
  attrib(4, 1, GL_UNSIGNED_INT, offsetof(PtVertex, tet));
  attrib(5, 2, GL_FLOAT, offsetof(PtVertex, dt_min));
  // Geometry-shader path: points with t and dt, four indices per tetrahedron.
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  impl_->gs_vao = vao;
  attrib(0, 3, GL_FLOAT, offsetof(GsPoint, x));
  attrib(1, 1, GL_FLOAT, offsetof(GsPoint, t));
  attrib(2, 1, GL_FLOAT, offsetof(GsPoint, dt));
  glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);  // flat attributes come from the thick vertex

  glGenVertexArrays(1, &impl_->surface_vao);
  glBindVertexArray(impl_->surface_vao);
  glGenBuffers(1, &impl_->surface_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->surface_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 16, (void*)0);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 16, (void*)12);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL setup failed");
}

GlRenderer::~GlRenderer() {
  if (impl_->context) {
    impl_->make_current();
    impl_->delete_framebuffers();
    for (auto& row : impl_->programs)
      for (GLuint p : row) glDeleteProgram(p);
    for (GLuint p : impl_->ortho_ray) glDeleteProgram(p);
    for (GLuint p : impl_->persp_ray) glDeleteProgram(p);
    glDeleteProgram(impl_->surface_program);
    for (PersistentBuffer* b : {&impl_->vbo, &impl_->ebo, &impl_->ssbo, &impl_->gs_vbo, &impl_->gs_ebo})
      b->release();
    glDeleteBuffers(1, &impl_->surface_vbo);
    GLuint vaos[] = {impl_->vao, impl_->gs_vao, impl_->surface_vao};
    glDeleteVertexArrays(3, vaos);
    // Unbind before destroying: a destroyed context left current made the next renderer's
    // OSMesaMakeCurrent crash (two renderers destroyed at exit).
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(impl_->context);
  }
}

const GlInfo& GlRenderer::info() const { return impl_->info; }
int GlRenderer::width() const { return impl_->width; }
int GlRenderer::height() const { return impl_->height; }

void GlRenderer::resize(int width, int height) {
  if (width == impl_->width && height == impl_->height) return;
  impl_->make_current();
  impl_->width = width;
  impl_->height = height;
  impl_->make_framebuffers();
}

void GlRenderer::render(const DrawList& list, const Camera& camera, ImageF& image, PtStats* stats) {
  Impl& g = *impl_;
  if (camera.width != g.width || camera.height != g.height)
    throw std::invalid_argument("GlRenderer::render: camera size differs from the renderer's");
  PtStats local_stats;
  PtStats& st = stats ? *stats : local_stats;
  st = PtStats{};
  g.make_current();
  // Every position sent to OpenGL is relative to the camera's target, subtracted in double, and
  // so is the camera: float world coordinates of a grid at 2^30 would be rounded to 128 units
  // (and a 1e-9 cell far from the origin to nothing). What is visible lies around the target, so
  // the differences are as small as the view and float keeps them to its relative precision.
  const glm::dvec3 centre = camera.target;
  Camera local_camera = camera;
  local_camera.eye -= centre;
  local_camera.target = glm::dvec3(0.0);
  const glm::dmat4 vp = local_camera.view_proj();
  const glm::mat4 vpf(vp);
  const bool perspective = camera.projection == Projection::perspective;
  const bool use_ray =
      list.variant == PtVariant::ray || (list.variant == PtVariant::exact && perspective);
  const bool gs = list.classification == PtClassification::geometry_shader;
  // The ray variant on the geometry-shader path interpolates what is affine in the pixel instead
  // of intersecting per fragment: orthographic, the ray parameters at the four face planes;
  // perspective, the barycentric rates along the ray (the eye's barycentrics are flat).
  const bool ray_gs = use_ray && gs, ortho_ray = ray_gs && !perspective;
  const int pieces = ray_gs ? moment_pieces(list) : 0;
  const GLuint program = ray_gs ? (perspective ? g.persp_ray[pieces] : g.ortho_ray[pieces])
                                   : g.programs[gs ? 1 : 0][use_ray ? 3 : int(list.variant)];
  st.moment_pieces = pieces;

  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo[pieces == 1 ? 1 : 0]);
  glViewport(0, 0, g.width, g.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  glBlendEquation(list.compositing == Compositing::maximum ? GL_MAX : GL_FUNC_ADD);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);

  // Camera frame for the ray variant.
  const glm::dvec3 fwd = local_camera.forward();
  const glm::dvec3 right = glm::normalize(glm::cross(fwd, camera.up));
  const glm::dvec3 up = glm::cross(right, fwd);
  const double aspect = double(camera.width) / camera.height;
  const double half_h = perspective ? std::tan(glm::radians(camera.fovy_degrees) / 2.0)
                                    : camera.ortho_half_height;
  // Orthographic rays start on the near plane (so s >= 0 inside the view volume).
  const glm::dvec3 ray_eye =
      perspective ? local_camera.eye : local_camera.eye + fwd * camera.near_plane;

  // Every volume of the frame gets its own range of the persistent buffers, so no range is
  // rewritten while a draw that reads it may still be queued.
  std::size_t total_tets = 0, total_points = 0;
  for (const VolumeItem& item : list.volumes) {
    const ThickTetMesh& mesh = *item.mesh;
    if (mesh.t.size() != mesh.points.size() || mesh.dt.size() != mesh.points.size())
      throw std::invalid_argument("ThickTetMesh: t and dt need one value per point");
    total_tets += mesh.tets.size();
    total_points += mesh.points.size();
  }
  if (gs) {
    if (total_points > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("GlRenderer: too many points for 32-bit indices");
    g.reserve_gs(total_points, total_tets);
  } else {
    if (total_tets * kVerticesPerTet > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("GlRenderer: too many tetrahedra for 32-bit indices");
    g.reserve_cpu(total_tets, use_ray);
  }

  Clock::time_point t0;
  std::size_t tet_offset = 0, point_offset = 0;
  for (const VolumeItem& item : list.volumes) {
    const ThickTetMesh& mesh = *item.mesh;
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "u_vp"), 1, GL_FALSE, glm::value_ptr(vpf));
    glUniform1f(glGetUniformLocation(program, "u_tau"), float(item.tau));
    const int knots = std::min<int>(kMaxKnots, int(item.colours.colours.size()));
    std::vector<float> kt(kMaxKnots, 0.0f), kc(kMaxKnots * 3, 1.0f);
    for (int i = 0; i < knots; ++i) {
      kt[i] = i < int(item.colours.times.size()) ? float(item.colours.times[i]) : 0.0f;
      for (int c = 0; c < 3; ++c) kc[i * 3 + c] = item.colours.colours[i][c];
    }
    std::vector<float> kinv(kMaxKnots, 0.0f);
    for (int i = 0; i + 1 < knots; ++i) {
      const double width = double(kt[i + 1]) - double(kt[i]);
      kinv[i] = width > 0 ? float(1.0 / width) : 1e30f;  // equal knots: a step
    }
    glUniform1fv(glGetUniformLocation(program, "u_knot_inv"), kMaxKnots, kinv.data());
    glUniform1i(glGetUniformLocation(program, "u_knots"), std::max(1, knots));
    glUniform1fv(glGetUniformLocation(program, "u_knot_t"), kMaxKnots, kt.data());
    glUniform3fv(glGetUniformLocation(program, "u_knot_c"), kMaxKnots, kc.data());
    if (ortho_ray) {
      // NDC depth per world unit along the view direction (row 2 of the view-projection).
      const double depth_rate = vp[0][2] * fwd.x + vp[1][2] * fwd.y + vp[2][2] * fwd.z;
      glUniform1f(glGetUniformLocation(program, "u_dt_scale"),
                  float(item.tau / std::abs(depth_rate)));
    } else if (use_ray) {
      const glm::vec3 e(ray_eye), f(fwd), r(right * half_h * aspect), u(up * half_h);
      glUniform3fv(glGetUniformLocation(program, "u_eye"), 1, glm::value_ptr(e));
      glUniform3fv(glGetUniformLocation(program, "u_forward"), 1, glm::value_ptr(f));
      glUniform3fv(glGetUniformLocation(program, "u_right"), 1, glm::value_ptr(r));
      glUniform3fv(glGetUniformLocation(program, "u_up"), 1, glm::value_ptr(u));
      glUniform2f(glGetUniformLocation(program, "u_viewport"), float(g.width), float(g.height));
      glUniform1i(glGetUniformLocation(program, "u_ortho"), perspective ? 0 : 1);
      if (!gs) glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 0, g.ssbo.id,
                                 GLintptr(tet_offset * sizeof(RayTet)),
                                 GLsizeiptr(std::max<std::size_t>(1, mesh.tets.size()) * sizeof(RayTet)));
    }
    const std::size_t n = mesh.tets.size();
    const glm::dvec3 shift = mesh_shift(mesh, centre);
    st.tets += n;
    if (gs) {
      glBindVertexArray(g.gs_vao);
      t0 = Clock::now();
      GsPoint* pts = g.gs_vbo.as<GsPoint>() + point_offset;
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.points.size(), 16384),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            const glm::dvec3 q = relative_to(mesh.points[i], shift);
                            pts[i] = GsPoint{float(q.x), float(q.y), float(q.z),
                                             float(mesh.t[i]), float(mesh.dt[i])};
                          }
                        });
      st.classify_s += seconds_since(t0);
      std::uint32_t* idx = g.gs_ebo.as<std::uint32_t>() + tet_offset * 4;
      for (std::size_t first = 0; first < n; first += kBatchTets) {
        const std::size_t count = std::min(kBatchTets, n - first);
        t0 = Clock::now();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count, 16384),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            for (std::size_t i = r.begin(); i != r.end(); ++i)
                              for (int k = 0; k < 4; ++k)
                                idx[i * 4 + k] = std::uint32_t(mesh.tets[i][k] + point_offset);
                          });
        st.classify_s += seconds_since(t0);
        t0 = Clock::now();
        glDrawElements(GL_LINES_ADJACENCY, GLsizei(count * 4), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>((tet_offset + first) * 4 * sizeof(std::uint32_t)));
        glFlush();
        st.upload_draw_s += seconds_since(t0);
      }
      // The triangle count is decided in the shader; it is not read back (a query would stall).
    } else {
      glBindVertexArray(g.vao);
      PtVertex* verts = g.vbo.as<PtVertex>() + tet_offset * kVerticesPerTet;
      std::uint32_t* idx = g.ebo.as<std::uint32_t>() + tet_offset * kIndicesPerTet;
      RayTet* rays = use_ray ? g.ssbo.as<RayTet>() + tet_offset : nullptr;
      for (std::size_t first = 0; first < n; first += kBatchTets) {
        const std::size_t count = std::min(kBatchTets, n - first);
        t0 = Clock::now();
        std::atomic<std::size_t> triangles{0};
        tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count, 4096),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            std::size_t local = 0;
                            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              local += std::size_t(classify_tet(
                                  mesh, i, shift, vp, std::uint32_t(i),
                                  std::uint32_t(tet_offset + i), verts + i * kVerticesPerTet,
                                  idx + i * kIndicesPerTet));
                              if (rays) ray_tet(mesh, i, shift, rays[i]);
                            }
                            triangles += local;
                          });
        st.triangles += triangles.load();
        st.classify_s += seconds_since(t0);
        t0 = Clock::now();
        glDrawElements(GL_TRIANGLES, GLsizei(count * kIndicesPerTet), GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>((tet_offset + first) * kIndicesPerTet *
                                                     sizeof(std::uint32_t)));
        glFlush();
        st.upload_draw_s += seconds_since(t0);
      }
    }
    tet_offset += n;
    point_offset += mesh.points.size();
  }

  // Boundary surfaces: each crossing adds opacity_depth x shade to the optical depth.
  for (const SurfaceItem& item : list.surfaces) {
    const TriMesh3& mesh = *item.mesh;
    std::vector<float> buf(mesh.triangles.size() * 12);
    const glm::dvec3 shift = mesh_shift(mesh, centre);
    tbb::parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t i) {
      const auto& tri = mesh.triangles[i];
      glm::dvec3 p[3];
      for (int k = 0; k < 3; ++k) p[k] = relative_to(mesh.points[tri[k]], shift);
      const glm::dvec3 nrm = glm::cross(p[1] - p[0], p[2] - p[0]);
      const double len = glm::length(nrm);
      const double shade = len > 0 ? 0.3 + 0.7 * std::abs(glm::dot(nrm / len, fwd)) : 0.0;
      for (int k = 0; k < 3; ++k) {
        float* v = &buf[i * 12 + k * 4];
        v[0] = float(p[k].x), v[1] = float(p[k].y), v[2] = float(p[k].z);
        v[3] = float(shade * item.opacity_depth);
      }
    });
    t0 = Clock::now();
    glUseProgram(g.surface_program);
    glUniformMatrix4fv(glGetUniformLocation(g.surface_program, "u_vp"), 1, GL_FALSE,
                       glm::value_ptr(vpf));
    glUniform3f(glGetUniformLocation(g.surface_program, "u_colour"), item.colour[0],
                item.colour[1], item.colour[2]);
    glBindVertexArray(g.surface_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.surface_vbo);
    glBufferData(GL_ARRAY_BUFFER, buf.size() * sizeof(float), buf.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(mesh.triangles.size() * 3));
    st.surface_triangles += mesh.triangles.size();
    st.upload_draw_s += seconds_since(t0);
  }

  t0 = Clock::now();
  glFinish();
  st.upload_draw_s += seconds_since(t0);
  t0 = Clock::now();
  const int channels = pieces == 1 ? 2 : 4;
  g.readback.resize(std::size_t(g.width) * g.height * channels);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, g.width, g.height, channels == 2 ? GL_RG : GL_RGBA, GL_FLOAT,
               g.readback.data());
  if (image.width != g.width || image.height != g.height) image = ImageF(g.width, g.height);
  const std::size_t in_row = std::size_t(g.width) * channels, out_row = std::size_t(g.width) * 4;
  if (pieces == 0) {
    for (int y = 0; y < g.height; ++y)  // OpenGL's row 0 is the bottom
      std::memcpy(&image.data[std::size_t(g.height - 1 - y) * out_row],
                  &g.readback[std::size_t(y) * in_row], out_row * sizeof(float));
  } else {
    float a[2][3], b[2][3];
    for (int j = 0; j < pieces; ++j)
      piece_coefficients(list.volumes.front().colours, j, a[j], b[j]);
    tbb::parallel_for(0, g.height, [&](int y) {
      const float* in = &g.readback[std::size_t(y) * in_row];
      float* out = &image.data[std::size_t(g.height - 1 - y) * out_row];
      for (int x = 0; x < g.width; ++x, in += channels, out += 4) {
        float D = 0, rgb[3] = {0, 0, 0};
        for (int j = 0; j < pieces; ++j) {
          const float m0 = in[2 * j], m1 = in[2 * j + 1];
          D += m0;
          for (int c = 0; c < 3; ++c) rgb[c] += a[j][c] * m0 + b[j][c] * m1;
        }
        out[0] = rgb[0], out[1] = rgb[1], out[2] = rgb[2], out[3] = D;
      }
    });
  }
  st.readback_s = seconds_since(t0);
  glBindVertexArray(0);
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(err) + " while rendering");
}

ImageF GlRenderer::render(const DrawList& list, const Camera& camera, PtStats* stats) {
  ImageF image;
  render(list, camera, image, stats);
  return image;
}

}  // namespace tviv::render
