tviv_library(tviv_validate
  PUBLIC tviv_core tviv_geometry
  PRIVATE CGAL::CGAL CGAL::Eigen3_support tviv_tetgen)
