# tviv_library(NAME folder deps...): one library per pipeline stage, include/src mirrored.
# Sources are globbed (CONFIGURE_DEPENDS) so that one-function-per-file additions need no list edits.
function(tviv_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT srcs)  # a stage with no sources yet still gives a linkable library
    set(srcs ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
    file(WRITE ${srcs} "// ${name} has no sources yet\n")
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  if(TVIV_PREDICATE_STATS)
    target_compile_definitions(${name} PUBLIC TVIV_PREDICATE_STATS=1)
  endif()
endfunction()
