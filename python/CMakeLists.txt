# The Python module `tviv` (pybind11): built into ${CMAKE_BINARY_DIR}/python, so that
# PYTHONPATH=build/python imports it; its pytest suite runs under ctest (python_pytest).
#
# The interpreter is the one that has NumPy and pytest: a pyenv or venv python3 first on PATH
# often has neither, while Debian's python3-numpy / python3-pytest are /usr/bin/python3's.
# Python_EXECUTABLE on the command line overrides the search.
# Not in the sanitizer builds: an instrumented extension needs the sanitizer runtime preloaded
# into python3, and the passes cover the C++ code the module only wraps.
if(TVIV_SANITIZE OR TVIV_TSAN)
  message(STATUS "tviv: the Python module is off in sanitizer builds")
  return()
endif()
if(NOT Python_EXECUTABLE)
  find_program(tviv_python_on_path NAMES python3)
  foreach(candidate ${tviv_python_on_path} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy, pytest"
                      RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
      if(has_numpy EQUAL 0)
        set(Python_EXECUTABLE "${candidate}" CACHE FILEPATH "Python for the tviv module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "tviv: the Python module is off (needs the Debian packages pybind11-dev, "
                 "python3-dev, python3-numpy, python3-pytest; scripts/install-deps.sh)")
  return()
endif()
message(STATUS "tviv: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

# The module is a shared object, so the static libraries it links are compiled as position-
# independent code (CGAL's thread-local statics otherwise cannot be relocated into it). With
# -fno-semantic-interposition GCC still inlines and calls the libraries' own functions directly,
# as in the default PIE build, so the command's code is not slowed by the flag.
foreach(lib tviv_core tviv_geometry tviv_validate tviv_render tviv_scene_objects)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endif()
endforeach()

# tviv_scene_objects (apps/): the --data / --steps rules of the command line (synthetic names,
# "i:j"), so a Python call opens a series exactly as `tviv ... --data` does, with the same error
# lines, and the scene runner, so tviv.render streams a series as `tviv render` does.
pybind11_add_module(tviv_python MODULE
  src/module.cpp src/render.cpp src/boundaries.cpp)
target_link_libraries(tviv_python PRIVATE tviv_scene_objects tviv_render tviv_validate
                      tviv_geometry tviv_core CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
set_target_properties(tviv_python PROPERTIES
  OUTPUT_NAME tviv
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

if(TVIV_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;TVIV_BIN=$<TARGET_FILE:tviv>;TVIV_DATA_DIR=${TVIV_DATA_DIR}"
    TIMEOUT 120)
endif()

# The ParaView plugin (python/paraview/) against `tviv project`: python/tests/paraview_plugin.py,
# run by pvpython (Debian python3-paraview). Without pvpython the script runs under the module's
# Python, finds no ParaView and exits 77: ctest shows it as skipped, with the reason in its output.
if(TVIV_BUILD_TESTS)
  find_program(TVIV_PVPYTHON pvpython DOC "ParaView's Python (the plugin test)")
  if(TVIV_PVPYTHON)
    set(tviv_plugin_runner "${TVIV_PVPYTHON}")
  else()
    set(tviv_plugin_runner "${Python_EXECUTABLE}")
    message(STATUS "tviv: no pvpython: the ParaView plugin test (paraview_plugin) will skip "
                   "(Debian python3-paraview; scripts/install-deps.sh)")
  endif()
  add_test(NAME paraview_plugin
           COMMAND ${tviv_plugin_runner} ${CMAKE_CURRENT_SOURCE_DIR}/tests/paraview_plugin.py)
  set_tests_properties(paraview_plugin PROPERTIES
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;TVIV_BIN=$<TARGET_FILE:tviv>;TVIV_DATA_DIR=${TVIV_DATA_DIR}"
    SKIP_RETURN_CODE 77
    TIMEOUT 120)
endif()
