# One notebook per file: notebooks_cpp/NN_name.cpp -> notebook_NN_name; `notebooks` runs them all.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
set(runs)
foreach(src ${srcs})
  get_filename_component(base ${src} NAME_WE)
  add_executable(notebook_${base} ${src})
  target_link_libraries(notebook_${base} PRIVATE tviv_render tviv_validate tviv_geometry tviv_core)
  list(APPEND runs COMMAND notebook_${base} --data ${TVIV_DATA_DIR}
       --out ${CMAKE_BINARY_DIR}/notebooks)
endforeach()
if(runs)
  add_custom_target(notebooks ${runs} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL)
endif()
