// Geometry-shader classification: the vertex shader only transforms the mesh points.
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
