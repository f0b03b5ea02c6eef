#!/usr/bin/env bash
# The full test suite: install what is missing, build (Release), run ctest; then the fuzz smoke
# run (every reader's libFuzzer target for a few seconds) and the sanitizer passes (ASan + UBSan
# over the core, geometry, validate and command tests; TSan over the concurrency tests). Real data
# is read from TVIV_DATA_DIR (default ../shared/data); tests that need it skip where it is absent.
#   TVIV_QUICK_CHECK=1 skips the fuzz and sanitizer passes (a developer's fast loop).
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
if [ -z "${TVIV_QUICK_CHECK:-}" ]; then
  start=$SECONDS
  scripts/fuzz-smoke.sh
  echo "tviv: fuzz smoke took $((SECONDS - start)) s" >&2
  start=$SECONDS
  scripts/sanitize-tests.sh
  echo "tviv: sanitizer passes took $((SECONDS - start)) s" >&2
fi
