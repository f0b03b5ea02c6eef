# One notebook per file: notebooks_cpp/NN_name.cpp -> notebook_NN_name. The `notebooks` target runs
# them all on the full inputs (reports in build/notebooks/NN_name/report.md); the test suite runs
# each in --quick mode (same code, smaller inputs), reports in build/notebooks-quick/.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
set(runs)
foreach(src ${srcs})
  get_filename_component(base ${src} NAME_WE)
  add_executable(notebook_${base} ${src})
  target_link_libraries(notebook_${base} PRIVATE tviv_render tviv_validate tviv_geometry tviv_core)
  target_compile_definitions(notebook_${base} PRIVATE TVIV_BINARY_DIR="${CMAKE_BINARY_DIR}"
                             TVIV_NOTEBOOK_MPI=$<BOOL:${TVIV_MPI}>)
  list(APPEND runs COMMAND notebook_${base} --data ${TVIV_DATA_DIR} --out ${CMAKE_BINARY_DIR}/notebooks)
  if(TVIV_BUILD_TESTS)
    add_test(NAME notebook_${base}_quick
             COMMAND notebook_${base} --quick --data ${TVIV_DATA_DIR}
                     --out ${CMAKE_BINARY_DIR}/notebooks-quick
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(notebook_${base}_quick PROPERTIES TIMEOUT 600)
  endif()
endforeach()
# Without the real data a notebook says so (in its report and on standard output) and still runs
# its synthetic parts: notebook 1 in --quick mode against an empty data folder.
if(TVIV_BUILD_TESTS AND TARGET notebook_01_table3)
  set(empty_data ${CMAKE_BINARY_DIR}/notebooks-empty-data)
  file(MAKE_DIRECTORY ${empty_data})
  add_test(NAME notebook_01_table3_without_data
           COMMAND notebook_01_table3 --quick --data ${empty_data}
                   --out ${CMAKE_BINARY_DIR}/notebooks-without-data
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(notebook_01_table3_without_data PROPERTIES TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "real data missing under.*wrote .*report.md")
endif()
if(runs)
  add_custom_target(notebooks ${runs} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL
                    COMMENT "Running the notebooks; reports in ${CMAKE_BINARY_DIR}/notebooks")
  add_dependencies(notebooks tviv)
endif()
