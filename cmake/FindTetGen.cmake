# FindTetGen: TetGen as a library (Debian libtet1.5-dev), as the imported target TetGen::TetGen.
# Used by tviv's own build and installed beside tvivConfig.cmake, so that a project linking the
# (static) tviv libraries finds TetGen the same way. Sets TetGen_FOUND, TETGEN_INCLUDE_DIR and
# TETGEN_LIBRARY (cache entries: set them to use a TetGen elsewhere).
find_path(TETGEN_INCLUDE_DIR tetgen.h)
find_library(TETGEN_LIBRARY NAMES tet)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(TetGen REQUIRED_VARS TETGEN_LIBRARY TETGEN_INCLUDE_DIR)
mark_as_advanced(TETGEN_INCLUDE_DIR TETGEN_LIBRARY)
if(TetGen_FOUND AND NOT TARGET TetGen::TetGen)
  add_library(TetGen::TetGen UNKNOWN IMPORTED)
  set_target_properties(TetGen::TetGen PROPERTIES
    IMPORTED_LOCATION "${TETGEN_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${TETGEN_INCLUDE_DIR}"
    # tetgen.h declares the library interface (tetgenio, tetrahedralize) only with TETLIBRARY.
    INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)
endif()
