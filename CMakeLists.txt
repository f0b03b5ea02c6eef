cmake_minimum_required(VERSION 3.25)
project(tviv VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: geometry and rendering are unusably slow at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TVIV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TVIV_TSAN "Build with ThreadSanitizer" OFF)
option(TVIV_NATIVE "Compile with -march=native (not portable; off by default)" OFF)
option(TVIV_PREDICATE_STATS "Count predicate calls and filter failures (costs time; off by default)" OFF)
option(TVIV_BUILD_TESTS "Build the test suite" ON)
option(TVIV_BUILD_BENCH "Build the benchmarks" ON)
option(TVIV_BUILD_NOTEBOOKS "Build the C++ notebooks" ON)
option(TVIV_PYTHON "Build the Python module (python/; on where pybind11 and Python are found)" ON)
# Distributed runs over MPI ranks (apps/tviv/distributed.hpp): on where MPI is found (Open MPI from
# Debian, openmpi-bin + libopenmpi-dev); without it the tviv program runs as one process only.
option(TVIV_MPI "Build tviv with MPI (mpirun -np N tviv ...; on where MPI is found)" ON)
option(TVIV_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; see fuzz/CMakeLists.txt)" OFF)
# Compile options for the test programs and the tviv program's own sources (apps/tviv), not the
# libraries: the ASan build (scripts/configure-asan.sh) gives -O0 here, where speed does not
# matter and -O1 costs about twice the compile time under ASan (bench/RESULTS.md, CI time).
set(TVIV_HARNESS_COMPILE_OPTIONS "" CACHE STRING
    "extra compile options for the test programs and apps/tviv (not the libraries)")
set(TVIV_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real data sets (see its README); tests skip where absent")

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports impossible std::string overlaps at -O2 (GCC bug 105329): noise, not a finding.
  add_compile_options(-Wno-restrict)
endif()
if(TVIV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TVIV_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(TVIV_NATIVE)
  add_compile_options(-march=native)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(TvivDependencies)
include(TvivHelpers)

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(validate)
add_subdirectory(render)
add_subdirectory(apps)
include(TvivPackage)  # install rules and the CMake package (after the targets it installs)

if(TVIV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TVIV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TVIV_BUILD_NOTEBOOKS)
  add_subdirectory(notebooks_cpp)
endif()
if(TVIV_PYTHON)
  add_subdirectory(python)
endif()
if(TVIV_FUZZ)
  add_subdirectory(fuzz)
endif()
