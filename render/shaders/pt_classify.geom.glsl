// Geometry-shader classification: one lines_adjacency primitive (the tetrahedron's four vertices)
// is classified here, in float, and emitted as two triangle strips (4 triangles: A C T B | B D T A;
// 3 triangles: J K T L | L J T), or for the covering-triangle ray path (COVER_ORTHO, COVER_PERSP)
// as one triangle covering the silhouette.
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
#if COVER_ORTHO
uniform float u_dt_scale;  // tau x world length per unit of NDC depth along the rays
noperspective out vec3 v_entry;
noperspective out vec3 v_exit;
noperspective out vec2 v_base;
flat out vec3 v_slope;
vec4 z4, inv_b;
int entry_face[3], exit_face[3];
vec2 slope;
#endif
#if COVER_PERSP
uniform vec3 u_eye;
uniform vec3 u_forward;
noperspective out vec4 v_rate;
noperspective out vec2 v_rate_t;
flat out vec4 v_eye_l;
flat out vec2 v_eye_t;
vec4 rate[4], eye_l;
vec2 rate_t[4], eye_t;
#endif
#if COVER
#if MOMENTS == 0
flat out vec3 v_ca;
flat out vec3 v_cb;
#elif MOMENTS == 2
flat out float v_piece;
#endif
void colour_of(vec4 t4) {
  colour_of_range(min(min(t4.x, t4.y), min(t4.z, t4.w)), max(max(t4.x, t4.y), max(t4.z, t4.w)));
}
#endif

vec3 limits;

float product_of(float dz, vec2 dt) {
#if CHEAP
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
#if COVER
// Every interpolated output is affine in the screen position (noperspective), so the values at
// a point P + k (X - P) of the screen are those extrapolated from the vertices P and X. Positions
// are NDC with w = 1, and extrapolated corners keep P's depth (inside the clip volume).
struct Corner { vec4 pos; vec4 v4; vec2 v2; };
Corner corner(int k) {
  Corner r;
  r.pos = vec4(gl_in[k].gl_Position.xyz / gl_in[k].gl_Position.w, 1.0);
#if COVER_ORTHO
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
#if COVER_ORTHO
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
#if COVER_PERSP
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
#if COVER_ORTHO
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
#if COVER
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
