#!/usr/bin/env bash
# The sanitizer passes of the test suite (issue 8), part of the default test command
# (scripts/run-tests.sh). Each is narrowed to the tests whose code the sanitizer can judge, so
# that the whole CI stays under 30 minutes on a 2-core machine (times in bench/RESULTS.md, CI):
#
#  asan  AddressSanitizer + UndefinedBehaviorSanitizer (clang, -O1 -g1; the test programs and
#        tviv's own sources at -O0, TVIV_HARNESS_COMPILE_OPTIONS), in the build folder it
#        shares with the fuzz targets (scripts/configure-asan.sh): the libraries are compiled
#        once for both. Runs what handles untrusted bytes and memory:
#          - every core test (all readers and writers, series, atomic writes, the committed fuzz
#            regression inputs),
#          - the table cache and .xit tests (binary cache file, bounded cache with eviction,
#            held entries across eviction) and the table-cache fuzz regressions, less the few
#            cases listed in asan_skip below,
#          - the scene JSON tests,
#          - the CLI tests and the bad-input matrix (tests/apps: the ASan-built tviv program is
#            run on every bad input class; a sanitizer report there changes its exit code or
#            adds stderr lines, which fails the row).
#        Left out: extraction/projection/table-generation/validator unit tests (exact CGAL
#        arithmetic on in-memory meshes, no untrusted bytes; their cost is CGAL under ASan),
#        the stress families and the renderer (llvmpipe: Mesa's code, not ours).
#  tsan  ThreadSanitizer (clang, -O1 -g1), build-tsan, tviv_core + tviv_geometry only: the
#        concurrency tests of tests/geometry/threads_test.cpp (8 std::threads sharing one lazy
#        table cache, unbounded and evicting under each policy; concurrent extractions sharing
#        one cache; concurrent projections; each output compared with a serial run). The
#        TBB-parallel 1-vs-2-thread tests are not run under TSan: libtbb.so is not instrumented,
#        so TSan reports every TBB handoff (why, and why no suppression: scripts/tsan.supp);
#        they run in the Release pass.
#  Both are built with TVIV_MPI=OFF: Open MPI's allocations that live until exit and its
#  progress threads would be reported as leaks and races in code that is not ours; the MPI runs
#  (tests/apps/mpi_test.cpp) are tested in the Release pass.
#
# A finding fails the run: ASan and UBSan abort the process (abort_on_error, halt_on_error),
# TSan exits at its first report (halt_on_error); ctest then reports the test as failed and
# this script exits non-zero. Before each pass a canary with one known bug of each kind must be
# reported under the same flags and options, or the script stops (expect_caught below).
#   SANITIZE_PASSES="asan tsan"   (default both)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
data=${TVIV_DATA_DIR:+-DTVIV_DATA_DIR=$TVIV_DATA_DIR}
passes=${SANITIZE_PASSES:-asan tsan}

asan_tests=(
  test_core_atomic_file test_core_derived_series test_core_grid test_core_io_bad_input
  test_core_io_nrrd_raw test_core_io_plot3d test_core_io_series test_core_io_vtk_legacy
  test_core_io_vtk_xml test_core_io_writers test_core_regression test_core_synthetic
  test_core_time_series
  test_geometry_table_cache test_geometry_table_xit test_geometry_fuzz_regression
  test_geometry_tv4_format
  test_render_scene
  test_apps_bad_input test_apps_cli
)
# Left out of the ASan run although their programs are built: cases whose time under ASan
# (22-71 s each at load 9-10, 2026-12-12; 270 s of test time in all) is CGAL generating whole tables or thousands of entries in
# memory, not reading or writing bytes; the same reader, writer and eviction code runs in the
# other TableXit and TableCache cases (sparse round trip, bad files, persist and reload,
# eviction with held entries, capacity under concurrent lookups) and in the fuzz targets.
# The IJK-layout cases of test_geometry_table_xit (issue 16) are kept out too: the CI budget takes
# no new ASan rows, and the reader they exercise runs in BadFilesGiveOneClearError and fuzz_xit.
asan_skip='^TableXit\.(ImportMapsAnotherNumbering|RoundTripsWholeTables|IjksReaderSequenceTakesWrittenTables|CubeEdgesAndFacetsInIjksOrder|PolytopeSectionEqualsIjksPublishedTable|ReadsIjksDeclaredOrientation|OrientationRoundTripsAndOldLayoutFilesStillRead|GeneratorTextSurvivesXmlCharacters|CreationDateFollowsSourceDateEpoch)$|^AllPolicies/TableCachePolicyTest\.CapacityIsNeverExceeded/'
tsan_tests=(test_geometry_threads)

# ctest runs only the executables that were built: the test folders of the narrowed stages
# list the others as <name>_NOT_BUILT, which -E drops.

# The suppression files are read through a world-readable copy: as root, the bad-input matrix's
# permission rows run tviv as nobody, who may not be able to enter the clone's folder (a 0700
# home or `mktemp -d` folder); the sanitizer runtime aborts when it cannot read the file
# (issue 16). Where nobody cannot read even the copy, those rows skip with a message
# (tests/apps/bad_input_test.cpp, can_run_as_nobody).
supp_dir=$(mktemp -d /tmp/tviv-sanitizer-supp.XXXXXX)
trap 'rm -rf "$supp_dir"' EXIT
cp scripts/lsan.supp scripts/tsan.supp "$supp_dir/"
chmod 0755 "$supp_dir"
chmod 0644 "$supp_dir"/*.supp
# print_suppressions=0: LSan's table of suppressed leaks (Mesa's, scripts/lsan.supp) would
# otherwise be appended to the stderr of every tviv render/demo run and break the bad-input
# matrix's one-line check.
asan_env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
          LSAN_OPTIONS=suppressions=$supp_dir/lsan.supp:print_suppressions=0
          UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:abort_on_error=1)
tsan_env=(TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$supp_dir/tsan.supp)

# The run must fail on a finding: before each pass, a program with one known bug of each kind is
# built with the pass's flags and run with its options; it must exit non-zero (a few seconds).
expect_caught() {  # KIND FLAGS ENV... -- SOURCE
  local kind=$1 flags=$2; shift 2
  local envs=(); while [ "$1" != -- ]; do envs+=("$1"); shift; done; shift
  local dir; dir=$(mktemp -d "${TMPDIR:-/tmp}/tviv-canary.XXXXXX")
  printf '%s\n' "$1" >"$dir/c.cpp"
  # shellcheck disable=SC2086  # flags is a list
  clang++ -std=c++20 -g $flags "$dir/c.cpp" -o "$dir/c" -lpthread
  if (env "${envs[@]}" "$dir/c" >"$dir/log" 2>&1; exit $?) 2>/dev/null; then
    echo "sanitize-tests: a $kind bug was NOT reported; the pass would prove nothing" >&2
    cat "$dir/log" >&2; rm -rf "$dir"; exit 1
  fi
  grep -q -E 'ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error|WARNING: ThreadSanitizer' "$dir/log" || {
    echo "sanitize-tests: the $kind canary failed without a sanitizer report" >&2
    cat "$dir/log" >&2; rm -rf "$dir"; exit 1; }
  rm -rf "$dir"
}
asan_flags="-O1 -fsanitize=address,undefined"
canaries_asan() {
  expect_caught heap-overflow "$asan_flags" "${asan_env[@]}" -- \
    '#include <vector>
     int main(int c, char**) { std::vector<int> v(4); return v.data()[c + 3]; }'
  expect_caught leak "$asan_flags" "${asan_env[@]}" -- \
    '#include <cstdlib>
     void* volatile p; int main() { p = std::malloc(40); p = nullptr; return 0; }'
  expect_caught signed-overflow "$asan_flags" "${asan_env[@]}" -- \
    '#include <climits>
     int main(int c, char**) { int x = INT_MAX - 1 + c; return (x + 1) == 0; }'
}
canaries_tsan() {
  expect_caught data-race "-O1 -fsanitize=thread" "${tsan_env[@]}" -- \
    '#include <thread>
     int shared = 0;
     int main() { std::thread a([] { ++shared; }); std::thread b([] { ++shared; });
                  a.join(); b.join(); return shared == 7; }'
}

for pass in $passes; do
  start=$SECONDS
  case "$pass" in
    asan)
      build=${TVIV_ASAN_BUILD:-build-asan}
      scripts/configure-asan.sh
      cmake --build "$build" -j "$jobs" --target "${asan_tests[@]}"
      echo "sanitize-tests: asan build took $((SECONDS - start)) s" >&2
      run=$SECONDS
      canaries_asan
      env "${asan_env[@]}" ctest --test-dir "$build" -j "$jobs" --output-on-failure --timeout 900 \
        -E "_NOT_BUILT\$|$asan_skip"
      echo "sanitize-tests: asan tests took $((SECONDS - run)) s" >&2
      ;;
    tsan)
      build=${TVIV_TSAN_BUILD:-build-tsan}
      flags="-O1 -g1 -DNDEBUG"
      CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" \
        -DTVIV_TSAN=ON -DTVIV_MPI=OFF -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF \
        "-DTVIV_TEST_STAGES=geometry" -DTVIV_TESTS_BUILD_CLI=OFF $data >/dev/null
      cmake --build "$build" -j "$jobs" --target "${tsan_tests[@]}"
      echo "sanitize-tests: tsan build took $((SECONDS - start)) s" >&2
      run=$SECONDS
      canaries_tsan
      env "${tsan_env[@]}" ctest --test-dir "$build" -j 1 --output-on-failure --timeout 900 -R '^Threads\.'
      echo "sanitize-tests: tsan tests took $((SECONDS - run)) s" >&2
      ;;
    *) echo "sanitize-tests: unknown pass '$pass'" >&2; exit 2 ;;
  esac
done
