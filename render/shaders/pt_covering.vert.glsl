// Covering triangles from the CPU (PtPath::cpu_covering_triangle, orthographic ray variant): the
// CPU (gl/cpu_classification.hpp, cover_tet) has placed each corner in NDC with the ray parameter
// at the tetrahedron's four face planes there, and the flat values the fragment shader needs to
// intersect and integrate (COVER_FACES in pt.frag.glsl), so this stage passes them on. The flat
// values come from the provoking (first) vertex of each triangle.
layout(location = 0) in vec3 a_ndc;
layout(location = 1) in vec4 a_face;
layout(location = 2) in vec4 a_rate;
layout(location = 3) in vec4 a_t4;
layout(location = 4) in vec4 a_dt4;
noperspective out vec4 v_face;
flat out vec4 v_rate;
flat out vec4 v_t4;
flat out vec4 v_dt4;
#if MOMENTS == 0
flat out vec3 v_ca;
flat out vec3 v_cb;
#elif MOMENTS == 2
flat out float v_piece;
#endif
void main() {
  gl_Position = vec4(a_ndc, 1.0);
  v_face = a_face;
  v_rate = a_rate;
  v_t4 = a_t4;
  v_dt4 = a_dt4;
#if MOMENTS == 0 || MOMENTS == 2
  colour_of_range(min(min(a_t4.x, a_t4.y), min(a_t4.z, a_t4.w)),
                  max(max(a_t4.x, a_t4.y), max(a_t4.z, a_t4.w)));
#endif
#if MOMENTS == 0
  v_ca = colour_a;
  v_cb = colour_b;
#elif MOMENTS == 2
  v_piece = piece;
#endif
}
