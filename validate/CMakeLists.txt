# tviv_render: the mutation catalog (mutations.hpp) renders images and compares PT with the CPU
# reference; render depends on core only, so there is no cycle.
tviv_library(tviv_validate
  PUBLIC tviv_core tviv_geometry tviv_render nlohmann_json::nlohmann_json  # check_report.hpp
  PRIVATE CGAL::CGAL CGAL::Eigen3_support TetGen::TetGen)
