#!/usr/bin/env bash
# Fuzz smoke run: builds the libFuzzer targets (fuzz/, clang, ASan + UBSan) in build-fuzz, writes
# the seed corpus (the project's own writers plus small copies of the real files, never
# committed), adds the committed crash regressions (tests/data/regressions/<target>/), and runs
# every target for FUZZ_SECONDS (default 5) seconds. Exits non-zero if any target crashes, leaks,
# hangs or fails to build; crash inputs are kept in build-fuzz/artifacts/.
#   FUZZ_SECONDS=60 scripts/fuzz-smoke.sh             # longer run
#   FUZZ_TARGETS="vti csv" scripts/fuzz-smoke.sh      # only some targets
#   FUZZ_CORPUS=DIR     keep the generated corpus in DIR/<target> (default: a temporary folder)
#   FUZZ_KEEP_GOING=1   long runs: fork mode, record crashes/ooms/timeouts and go on
#   FUZZ_NO_BUILD=1     use the targets already built (e.g. for a second run in parallel)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-5}
build=${TVIV_FUZZ_BUILD:-build-fuzz}
jobs=${FUZZ_BUILD_JOBS:-$(nproc 2>/dev/null || echo 2)}
data=${TVIV_DATA_DIR:-../shared/data}

if ! command -v clang++ >/dev/null; then
  echo "fuzz-smoke: clang++ not found (Debian package: clang)" >&2
  exit 1
fi
if [ -z "${FUZZ_NO_BUILD:-}" ]; then
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTVIV_FUZZ=ON \
  -DTVIV_BUILD_TESTS=OFF -DTVIV_BUILD_BENCH=OFF -DTVIV_BUILD_NOTEBOOKS=OFF >/dev/null
cmake --build "$build" --target tviv_fuzz_all -j "$jobs"
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/tviv-fuzz-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT
seeds="$work/seeds"
"$build/fuzz/tviv_fuzz_seeds" "$seeds"

# Small real files as extra seeds (copied at run time; absent data is skipped).
add_real() {  # TARGET FILE
  if [ -f "$data/$2" ]; then
    mkdir -p "$seeds/$1"
    cp "$data/$2" "$seeds/$1/real-$(basename "$2")"
  fi
}
add_real vti viscous-fingers/001_density_001_064_2.0.vti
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
  dict="fuzz/$name.dict"
  case $name in vti|vts|vtu|pvd) dict=fuzz/vtk_xml.dict ;; esac
  [ -f "$dict" ] && extra+=(-dict="$dict")
  if "$bin" "${extra[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$name-" "${dirs[@]}" \
      >"$log" 2>&1; then
    stats=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
    [ -z "$stats" ] && stats=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
    crashes=$(grep -c 'Test unit written' "$log" || true)
    echo "fuzz-smoke: $name ok (${stats:-?} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs, $crashes crash inputs recorded)"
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
