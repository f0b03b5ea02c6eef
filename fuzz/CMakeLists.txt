# libFuzzer targets, one per reader (fuzz_<format>), and the seed writer tviv_fuzz_seeds.
# Enabled by -DTVIV_FUZZ=ON in a build folder of its own, with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTVIV_FUZZ=ON -DTVIV_BUILD_TESTS=OFF \
#     -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF
#   cmake --build build-fuzz --target tviv_fuzz_all
# (scripts/fuzz-smoke.sh does this and runs each target briefly). The project's libraries are
# compiled with coverage instrumentation for libFuzzer plus ASan and UBSan, and everything that
# links them gets the sanitizer runtimes, so the rest of the build folder still links.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TVIV_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++ "
                      "(Debian package: clang)")
endif()

# UBSan findings abort (as ASan's do), so libFuzzer records them as crashes.
set(TVIV_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer)
foreach(lib tviv_core tviv_geometry tviv_validate tviv_render)
  if(TARGET ${lib})
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${TVIV_FUZZ_SANITIZERS})
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endif()
endforeach()

add_custom_target(tviv_fuzz_all)

# tviv_fuzz_target(NAME SOURCE LIBS...) -> executable fuzz_NAME
function(tviv_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${TVIV_FUZZ_SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  add_dependencies(tviv_fuzz_all fuzz_${name})
endfunction()

# Readers of core/io (read_dataset / open_series).
foreach(format vti vts vtu vtk nrrd plot3d pvd csv)
  tviv_fuzz_target(${format} fuzz_${format}.cpp tviv_core)
endforeach()
# The binary table cache file (geometry/table_cache).
tviv_fuzz_target(table_cache fuzz_table_cache.cpp tviv_geometry tviv_core)
# IJK .xit tables (geometry/table_xit).
tviv_fuzz_target(xit fuzz_xit.cpp tviv_geometry tviv_core)

# Render scene files (render/scene).
tviv_fuzz_target(scene fuzz_scene.cpp tviv_render tviv_core)

add_executable(tviv_fuzz_seeds make_seeds.cpp)
target_compile_options(tviv_fuzz_seeds PRIVATE ${TVIV_FUZZ_SANITIZERS})
target_link_libraries(tviv_fuzz_seeds PRIVATE tviv_geometry tviv_core ZLIB::ZLIB)
add_dependencies(tviv_fuzz_all tviv_fuzz_seeds)
