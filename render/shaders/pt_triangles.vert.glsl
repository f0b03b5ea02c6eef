// CPU classification: the PT triangles' vertices (thick vertex and silhouette) with dz, t, dt.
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
#if CHEAP
  v_product = u_tau * a_dz * 0.5 * (a_dt.x + a_dt.y);
#else
  v_product = u_tau * a_dz;
#endif
}
