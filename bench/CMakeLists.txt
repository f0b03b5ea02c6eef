# One benchmark executable per file: bench/<name>_bench.cpp -> bench_<name>.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${srcs})
  get_filename_component(base ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" base ${base})
  add_executable(bench_${base} ${src})
  target_link_libraries(bench_${base} PRIVATE tviv_render tviv_validate tviv_geometry tviv_core
                        benchmark::benchmark)
  target_compile_definitions(bench_${base} PRIVATE TVIV_DEFAULT_DATA_DIR="${TVIV_DATA_DIR}")
endforeach()
