tviv_library(tviv_render
  PUBLIC tviv_core glm::glm
  PRIVATE PkgConfig::OSMESA PNG::PNG CGAL::CGAL TBB::tbb)
target_compile_definitions(tviv_render PRIVATE GL_GLEXT_PROTOTYPES)
