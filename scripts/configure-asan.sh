#!/usr/bin/env bash
# Configures the one ASan + UBSan build folder (default build-asan) that both the sanitizer test
# pass (scripts/sanitize-tests.sh) and the fuzz smoke run (scripts/fuzz-smoke.sh) build in, so
# the libraries, the expensive part (CGAL in tviv_geometry), are compiled once for both.
# clang (libFuzzer needs it); -O1 -g1: the usual sanitizer level (line numbers in reports;
# -O3 costs the same compile time here but hides nothing more); NDEBUG as in Release, so CGAL
# runs without its debug checks as it does in the real build. The test programs and tviv's own
# sources (TVIV_HARNESS_COMPILE_OPTIONS) at -O0: they drive the libraries, whose code is what
# the tests exercise, and -O1 doubles their compile time under ASan (bench/RESULTS.md, CI time).
# Extra arguments go to cmake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TVIV_ASAN_BUILD:-build-asan}
if ! command -v clang++ >/dev/null; then
  echo "configure-asan: clang++ not found (Debian package: clang)" >&2
  exit 1
fi
# A folder configured earlier with another compiler cannot be switched in place.
if [ -f "$build/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:FILEPATH=.*clang++' "$build/CMakeCache.txt"; then
  echo "configure-asan: $build was configured with another compiler; remove it first" >&2
  exit 1
fi
flags="-O1 -g1 -DNDEBUG"
# TVIV_MPI=OFF: Open MPI's own allocations (never freed at exit) would flood LeakSanitizer, and
# the MPI runs are tested in the Release pass.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" \
  -DTVIV_SANITIZE=ON -DTVIV_MPI=OFF -DTVIV_FUZZ=ON -DTVIV_BUILD_TESTS=ON -DTVIV_BUILD_BENCH=OFF \
  -DTVIV_BUILD_NOTEBOOKS=OFF "-DTVIV_TEST_STAGES=core;geometry;render;apps" \
  -DTVIV_HARNESS_COMPILE_OPTIONS=-O0 \
  ${TVIV_DATA_DIR:+-DTVIV_DATA_DIR="$TVIV_DATA_DIR"} "$@" >/dev/null
