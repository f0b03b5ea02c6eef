# One test executable per source file (tests/<stage>/<name>_test.cpp -> test_<stage>_<name>), so
# that a stage's tests build and fail independently. Each links its stage's library.
include(GoogleTest)

# TVIV_TEST_STAGES limits which stages get tests (the sanitizer passes build a subset).
set(TVIV_TEST_STAGES "core;geometry;validate;render;apps;deps" CACHE STRING "test stages to build")

option(TVIV_TESTS_BUILD_CLI "building a test also builds the tviv program it may run" ON)

function(tviv_add_tests stage)
  if(NOT stage IN_LIST TVIV_TEST_STAGES)
    return()
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*_test.cpp)
  foreach(src ${srcs})
    get_filename_component(base ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" base ${base})
    set(target test_${stage}_${base})
    add_executable(${target} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_environment.cpp)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_compile_options(${target} PRIVATE ${TVIV_HARNESS_COMPILE_OPTIONS})
    target_compile_definitions(${target} PRIVATE
      TVIV_TEST_BIN="$<TARGET_FILE:tviv>" TVIV_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      TVIV_TEST_DATA_DIR="${TVIV_DATA_DIR}")
    if(TVIV_TESTS_BUILD_CLI)  # the command-line tests run the tviv program
      add_dependencies(${target} tviv)
    endif()
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
    # DISCOVERY_MODE PRE_TEST: listing tests at build time would run every binary during the build.
    # Label: the stage, or "mpi" for the runs under mpirun (ctest -L mpi). One label only: a list
    # would be split into property names on its way through gtest_discover_tests.
    set(labels ${stage})
    if(base STREQUAL "mpi")
      set(labels mpi)
      if(TVIV_MPI AND MPIEXEC_EXECUTABLE)
        target_compile_definitions(${target} PRIVATE TVIV_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
      endif()
    endif()
    gtest_discover_tests(${target}
      DISCOVERY_MODE PRE_TEST
      DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "TVIV_DATA_DIR=${TVIV_DATA_DIR}" LABELS "${labels}")
  endforeach()
endfunction()

tviv_add_tests(core tviv_core tviv_tetgen)
tviv_add_tests(geometry tviv_geometry tviv_core CGAL::CGAL CGAL::Eigen3_support)
tviv_add_tests(validate tviv_validate tviv_geometry tviv_core)
tviv_add_tests(render tviv_render tviv_geometry tviv_core)
tviv_add_tests(apps tviv_core)
tviv_add_tests(deps CGAL::CGAL tviv_tetgen glm::glm PkgConfig::OSMESA)
