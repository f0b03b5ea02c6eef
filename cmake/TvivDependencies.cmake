# Every dependency is a Debian package. A missing one stops configuration with the package name.
include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)

macro(tviv_require found debian_package what)
  if(NOT ${found})
    message(FATAL_ERROR "tviv needs ${what}: install the Debian package '${debian_package}' "
                        "(apt-get install ${debian_package}), or run scripts/install-deps.sh")
  endif()
endmacro()

find_package(Threads REQUIRED)

find_package(CGAL QUIET)
tviv_require(CGAL_FOUND libcgal-dev "CGAL")
find_package(Eigen3 3.1.0 QUIET)
tviv_require(Eigen3_FOUND libeigen3-dev "Eigen3 (CGAL's dD triangulation)")
include(CGAL_Eigen3_support)

find_package(TetGen QUIET)  # cmake/FindTetGen.cmake (installed with the package too)
tviv_require(TetGen_FOUND libtet1.5-dev "TetGen")
# The libraries link TetGen::TetGen (an imported target, so the installed package can find it
# again); tviv_tetgen is the name the tests link.
add_library(tviv_tetgen INTERFACE)
target_link_libraries(tviv_tetgen INTERFACE TetGen::TetGen)

find_package(glm CONFIG QUIET)
tviv_require(glm_FOUND libglm-dev "GLM")

if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
tviv_require(OSMESA_FOUND libosmesa6-dev "OSMesa")

find_package(TBB CONFIG QUIET)
tviv_require(TBB_FOUND libtbb-dev "oneTBB")

# MPI is optional: TVIV_MPI asks for it, and a machine without it builds the one-process tviv.
if(TVIV_MPI)
  find_package(MPI QUIET COMPONENTS C)
  if(NOT MPI_C_FOUND)
    message(STATUS "tviv: MPI not found (Debian: openmpi-bin libopenmpi-dev): tviv runs as one process only")
    set(TVIV_MPI OFF)
  endif()
endif()

find_package(CLI11 CONFIG QUIET)
tviv_require(CLI11_FOUND libcli11-dev "CLI11")

find_package(nlohmann_json 3 CONFIG QUIET)
tviv_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

find_package(ZLIB QUIET)
tviv_require(ZLIB_FOUND zlib1g-dev "zlib")

find_package(PNG QUIET)
tviv_require(PNG_FOUND libpng-dev "libpng")

find_package(pugixml CONFIG QUIET)
tviv_require(pugixml_FOUND libpugixml-dev "pugixml (VTK XML readers)")

if(TVIV_BUILD_TESTS)
  find_package(GTest QUIET)
  tviv_require(GTest_FOUND libgtest-dev "GoogleTest")
endif()
if(TVIV_BUILD_BENCH)
  find_package(benchmark CONFIG QUIET)
  tviv_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
endif()
