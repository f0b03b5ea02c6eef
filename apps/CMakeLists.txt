file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tviv/*.cpp)
# The scene runner and the --data rules, compiled once for the program and the Python module
# (python/: tviv.render runs scenes through the same runner).
set(tviv_scene_sources scene_runner scene_canvas scene_framing scene_layers scene_tau series_arg)
list(TRANSFORM tviv_scene_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/tviv/)
list(TRANSFORM tviv_scene_sources APPEND .cpp)
list(REMOVE_ITEM srcs ${tviv_scene_sources})
add_library(tviv_scene_objects OBJECT ${tviv_scene_sources})
target_include_directories(tviv_scene_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tviv)
target_link_libraries(tviv_scene_objects PUBLIC tviv_render tviv_validate tviv_geometry tviv_core
                      CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_options(tviv_scene_objects PRIVATE ${TVIV_HARNESS_COMPILE_OPTIONS})
add_executable(tviv ${srcs})
target_link_libraries(tviv PRIVATE tviv_scene_objects tviv_render tviv_validate tviv_geometry
                      tviv_core CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_options(tviv PRIVATE ${TVIV_HARNESS_COMPILE_OPTIONS})
# A scene's relative data paths are also looked for in the data folder (TVIV_DATA_DIR at run
# time, else this one): the bundled render/scenes name their data relative to it.
get_filename_component(tviv_default_data_dir "${TVIV_DATA_DIR}" ABSOLUTE)
target_compile_definitions(tviv PRIVATE TVIV_DEFAULT_DATA_DIR="${tviv_default_data_dir}")
if(TVIV_MPI)
  # The C bindings only (the C++ bindings are deprecated); distributed.cpp is the one file using them.
  target_link_libraries(tviv PRIVATE MPI::MPI_C)
  # distributed_render.cpp compresses the depth images the ranks send.
  target_link_libraries(tviv PRIVATE ZLIB::ZLIB)
  # mpi.h would otherwise declare the (deprecated, separately linked) C++ bindings.
  target_compile_definitions(tviv PRIVATE TVIV_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
