tviv_library(tviv_geometry
  PUBLIC tviv_core CGAL::CGAL TBB::tbb
  PRIVATE CGAL::Eigen3_support TetGen::TetGen)
