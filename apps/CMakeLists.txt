file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tviv/*.cpp)
add_executable(tviv ${srcs})
target_link_libraries(tviv PRIVATE tviv_render tviv_validate tviv_geometry tviv_core
                      CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_options(tviv PRIVATE ${TVIV_HARNESS_COMPILE_OPTIONS})
