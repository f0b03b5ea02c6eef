#!/usr/bin/env bash
# The sanitizer passes of the test suite (issue 8): the suite built again with AddressSanitizer +
# UndefinedBehaviorSanitizer, and the concurrency tests (the shared table cache under many
# threads, parallel extraction and projection, determinism across thread counts) built with
# ThreadSanitizer. To stay inside CI's time budget the ASan pass runs the tests of core, apps,
# geometry and validate (every reader, writer and command, the tables, extraction, projection
# and validators) and leaves out the rendering and notebook tests, whose cost is in llvmpipe
# (Mesa's own code, not ours), and the long stress families.
#   SANITIZE_PASSES="asan tsan" (default both)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
data=${TVIV_DATA_DIR:+-DTVIV_DATA_DIR=$TVIV_DATA_DIR}
passes=${SANITIZE_PASSES:-asan tsan}

for pass in $passes; do
  case "$pass" in
    asan)
      cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DTVIV_SANITIZE=ON \
        -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF \
        "-DTVIV_TEST_STAGES=core;geometry;validate;apps" $data >/dev/null
      cmake --build build-asan -j "$jobs"
      # The stress families are long under ASan; they run in the Release pass.
      LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        ctest --test-dir build-asan -j "$jobs" --output-on-failure --timeout 900 -E 'Stress'
      ;;
    tsan)
      cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Release -DTVIV_TSAN=ON \
        -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF "-DTVIV_TEST_STAGES=geometry" \
        -DTVIV_TESTS_BUILD_CLI=OFF $data >/dev/null
      cmake --build build-tsan -j "$jobs" --target test_geometry_table_cache \
        test_geometry_extract_volume test_geometry_project_classify
      TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
        ctest --test-dir build-tsan -j 1 --output-on-failure --timeout 900 \
          -R '(Concurren|Thread|Determinis|Parallel)'
      ;;
    *) echo "sanitize-tests: unknown pass '$pass'" >&2; exit 2 ;;
  esac
done
