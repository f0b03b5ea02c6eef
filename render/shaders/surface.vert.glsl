// Boundary surfaces: rasterised triangles, each crossing adds a shaded weight.
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_weight;
uniform mat4 u_vp;
out float v_weight;
void main() { gl_Position = u_vp * vec4(a_pos, 1.0); v_weight = a_weight; }
