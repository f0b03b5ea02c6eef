// Boundary surfaces: colour x weight and the weight as optical depth.
in float v_weight;
uniform vec3 u_colour;
layout(location = 0) out vec4 o_depth;
void main() { o_depth = vec4(u_colour * v_weight, v_weight); }
