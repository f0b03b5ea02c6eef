#!/usr/bin/env bash
# The full test suite, what CI runs (.ci/run): install what is missing, build (Release), run
# ctest (unit, end-to-end, bad-input, interrupt, stress and the notebooks in --quick mode), then
# the sanitizer and fuzz passes of issue 8:
#   - scripts/sanitize-tests.sh asan: the tests of readers, writers, table cache, scene JSON and
#     the CLI bad-input matrix, built again with ASan + UBSan (clang) in build-asan;
#   - scripts/fuzz-smoke.sh: every libFuzzer target for FUZZ_SECONDS (default 5) s, built in the
#     same build-asan folder (the libraries are compiled once for both);
#   - scripts/sanitize-tests.sh tsan: the concurrency tests under ThreadSanitizer (build-tsan).
# What each pass covers and why, and their measured times: bench/RESULTS.md (CI section).
# Real data is read from TVIV_DATA_DIR (default ../shared/data); tests that need it skip where
# it is absent.
#   TVIV_SKIP_SANITIZERS=1   only the Release build and its ctest (a quick local loop; CI never
#                            sets it)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
start=$SECONDS
scripts/build.sh ${TVIV_DATA_DIR:+-DTVIV_DATA_DIR="$TVIV_DATA_DIR"}
echo "tviv: build took $((SECONDS - start)) s" >&2
jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 900
echo "tviv: tests took $((SECONDS - start)) s" >&2
# The installed package: examples/consumer built against ./build installed to a temporary prefix.
start=$SECONDS
scripts/test-install.sh
echo "tviv: install test took $((SECONDS - start)) s" >&2
if [ -n "${TVIV_SKIP_SANITIZERS:-}" ]; then
  echo "tviv: TVIV_SKIP_SANITIZERS set: sanitizer and fuzz passes skipped" >&2
  exit 0
fi
start=$SECONDS
SANITIZE_PASSES=asan scripts/sanitize-tests.sh
echo "tviv: asan+ubsan pass took $((SECONDS - start)) s" >&2
start=$SECONDS
scripts/fuzz-smoke.sh
echo "tviv: fuzz smoke took $((SECONDS - start)) s" >&2
start=$SECONDS
SANITIZE_PASSES=tsan scripts/sanitize-tests.sh
echo "tviv: tsan pass took $((SECONDS - start)) s" >&2
