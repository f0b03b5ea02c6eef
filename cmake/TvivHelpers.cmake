# tviv_library(NAME folder deps...): one library per pipeline stage, include/src mirrored.
# Each library is installed with its headers and exported (cmake/TvivPackage.cmake).
# Sources are globbed (CONFIGURE_DEPENDS) so that one-function-per-file additions need no list edits.
include(GNUInstallDirs)

function(tviv_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT srcs)  # a stage with no sources yet still gives a linkable library
    set(srcs ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
    file(WRITE ${srcs} "// ${name} has no sources yet\n")
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_features(${name} PUBLIC cxx_std_20)  # the headers use C++20 (std::span, ...)
  if(TVIV_PREDICATE_STATS)
    target_compile_definitions(${name} PUBLIC TVIV_PREDICATE_STATS=1)
  endif()
  # Installed as tviv::<stage> (tviv_core -> tviv::core), the same name in the build tree.
  string(REGEX REPLACE "^tviv_" "" stage ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${stage})
  add_library(tviv::${stage} ALIAS ${name})
  # One export set per stage, so that a consumer asking for some components loads (and finds the
  # dependencies of) only those (tvivConfig.cmake).
  install(TARGETS ${name} EXPORT tviv_${stage}Targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # Every public header; generated headers are private (render's shaders header is included
  # only by render/src), so none is installed.
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
endfunction()
