#!/usr/bin/env bash
# Fuzz smoke run: builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-asan, the
# folder the ASan test pass builds in too (scripts/configure-asan.sh; the libraries are compiled
# once for both), writes the seed corpus (the project's own writers plus copies of the real
# files, never committed), adds the committed crash regressions (tests/data/regressions/<target>/),
# and runs every target for FUZZ_SECONDS (default 5) seconds. Exits non-zero if any target
# crashes, leaks, hangs or fails to build; crash inputs are kept in <build>/artifacts/.
#   FUZZ_SECONDS=60 scripts/fuzz-smoke.sh             # longer run
#   FUZZ_TARGETS="vti csv" scripts/fuzz-smoke.sh      # only some targets
#   FUZZ_CORPUS=DIR     keep the generated corpus in DIR/<target> (default: a temporary folder)
#   FUZZ_KEEP_GOING=1   long runs: fork mode, record crashes/ooms/timeouts and go on
#   FUZZ_NO_BUILD=1     use the targets already built (e.g. for a second run in parallel)
#   FUZZ_SEEDS=DIR      copy the project-written seeds from DIR (an earlier tviv_fuzz_seeds DIR)
#   FUZZ_RUNS=N         stop a target after N executions (or FUZZ_SECONDS, whichever comes first)
#   FUZZ_TIMEOUT=S      an input running longer is a hang (default 10; raise it for niced runs on
#                       a loaded machine, where a fast input can wait seconds for a core)
#   TVIV_FUZZ_BUILD=DIR a build folder of its own (e.g. an -O3 one for long campaigns), configured
#                       with TVIV_FUZZ_CONFIGURE="cmake args" (default: the shared build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-5}
build=${TVIV_FUZZ_BUILD:-${TVIV_ASAN_BUILD:-build-asan}}
jobs=${FUZZ_BUILD_JOBS:-$(nproc 2>/dev/null || echo 2)}
data=${TVIV_DATA_DIR:-../shared/data}

if ! command -v clang++ >/dev/null; then
  echo "fuzz-smoke: clang++ not found (Debian package: clang)" >&2
  exit 1
fi
if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  if [ -n "${TVIV_FUZZ_CONFIGURE:-}" ]; then
    # shellcheck disable=SC2086  # a list of cmake arguments
    CC=clang CXX=clang++ cmake -S . -B "$build" -DTVIV_FUZZ=ON -DTVIV_BUILD_TESTS=OFF \
      -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF $TVIV_FUZZ_CONFIGURE >/dev/null
  else
    TVIV_ASAN_BUILD=$build scripts/configure-asan.sh
  fi
  cmake --build "$build" --target tviv_fuzz_all -j "$jobs"
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/tviv-fuzz-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT
seeds="$work/seeds"
if [ -n "${FUZZ_SEEDS:-}" ] && [ -d "$FUZZ_SEEDS" ]; then
  cp -r "$FUZZ_SEEDS" "$seeds"  # written by an earlier run (the table seeds take a while)
else
  "$build/fuzz/tviv_fuzz_seeds" "$seeds"
fi

# Small real files as extra seeds (copied at run time; absent data is skipped).
add_real() {  # TARGET FILE
  if [ -f "$data/$2" ]; then
    mkdir -p "$seeds/$1"
    cp "$data/$2" "$seeds/$1/real-$(basename "$2")"
  fi
}
for step in "$data"/viscous-fingers/*.vti; do
  [ -f "$step" ] && add_real vti "viscous-fingers/${step##*/}"
done
add_real vtu tetra/tetra.vtu
add_real vtk tetra/tetraMesh.vtk
add_real csv viscous-fingers/data.csv
add_real plot3d plot3d-combustor/combxyz.bin

# The reader fixtures (tests/data/io, written by VTK, gfortran, teem, numpy) as seeds too.
for f in tests/data/io/*.vti tests/data/io/*.vts tests/data/io/*.vtu tests/data/io/*.vtk \
         tests/data/io/*.nrrd; do
  [ -f "$f" ] || continue
  mkdir -p "$seeds/${f##*.}"
  cp "$f" "$seeds/${f##*.}/io-$(basename "$f")"
done
for q in tests/data/io/*.q; do
  [ -f "$q" ] && [ -f "${q%.q}.xyz" ] || continue
  mkdir -p "$seeds/plot3d"
  { cat "${q%.q}.xyz"; printf '\n--tviv-fuzz-plot3d-solution--\n'; cat "$q"; } \
    >"$seeds/plot3d/io-$(basename "${q%.q}")"
done

# ASan's periodic release of freed memory to the OS (madvise) stalled for over 10 s on this
# machine's VM under load, which libFuzzer reports as a hang of a 1 ms input; keep freed memory
# instead (RSS stays at the peak, -rss_limit_mb still applies). Findings are unaffected.
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_release_to_os_interval_ms=-1}
artifacts="$build/artifacts"
mkdir -p "$artifacts"
failed=()
for bin in "$build"/fuzz/fuzz_*; do
  [ -x "$bin" ] || continue
  name=${bin##*/fuzz_}
  if [ -n "${FUZZ_TARGETS:-}" ] && [[ " $FUZZ_TARGETS " != *" $name "* ]]; then continue; fi
  corpus="${FUZZ_CORPUS:-$work/corpus}/$name"
  log="${FUZZ_CORPUS:-$work}/$name.log"
  mkdir -p "$corpus" "$seeds/$name"
  dirs=("$corpus" "$seeds/$name")
  [ -d "tests/data/regressions/$name" ] && dirs+=("tests/data/regressions/$name")
  # -max_len 64 KiB: the real files are longer; libFuzzer reads their first 64 KiB (headers and
  # first blocks), which keeps the executions fast. -malloc_limit_mb: a small input that makes
  # a reader allocate gigabytes is a bug (the reader must check sizes against the file first).
  extra=()
  [ -n "${FUZZ_KEEP_GOING:-}" ] && extra=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  [ -n "${FUZZ_RUNS:-}" ] && extra+=(-runs="$FUZZ_RUNS")
  dict="fuzz/$name.dict"
  case $name in vti|vts|vtu|pvd) dict=fuzz/vtk_xml.dict ;; esac
  [ -f "$dict" ] && extra+=(-dict="$dict")
  t0=$SECONDS
  if "$bin" "${extra[@]}" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$name-" "${dirs[@]}" \
      >"$log" 2>&1; then
    stats=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
    [ -z "$stats" ] && stats=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
    # (slow-unit artifacts are not findings: an input over 10 s, which a loaded machine makes)
    crashes=$(grep 'Test unit written' "$log" | grep -vc 'slow-unit-' || true)
    rate=$(grep -E '^stat::average_exec_per_sec' "$log" | awk '{print $2}' || true)
    rss=$(grep -E '^stat::peak_rss_mb' "$log" | awk '{print $2}' || true)
    echo "fuzz-smoke: $name ok (${stats:-?} executions, ${rate:-?}/s, $((SECONDS - t0)) s, peak RSS ${rss:-?} MB, corpus $(ls "$corpus" | wc -l) inputs, $crashes crash inputs recorded)"
    [ -n "${FUZZ_KEEP_GOING:-}" ] && [ "$crashes" -gt 0 ] && failed+=("$name")
  else
    failed+=("$name")
    echo "fuzz-smoke: $name FAILED; last lines of its log:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written|terminate|what\(\)' "$log" | head -20 >&2 || true
    tail -n 5 "$log" >&2
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz-smoke: crashes in: ${failed[*]} (inputs in $artifacts/; reproduce: $build/fuzz/fuzz_NAME FILE)" >&2
  exit 1
fi
echo "fuzz-smoke: all targets ran ${seconds} s without a crash"
