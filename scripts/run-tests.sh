#!/usr/bin/env bash
# The full test suite: install what is missing, build (Release), run ctest (unit, end-to-end,
# bad-input, interrupt, stress and the notebooks in --quick mode). Real data is read from
# TVIV_DATA_DIR (default ../shared/data); tests that need it skip where it is absent.
#   TVIV_FULL_CHECK=1 also runs the fuzz smoke run (scripts/fuzz-smoke.sh) and the sanitizer
#   passes (scripts/sanitize-tests.sh: ASan+UBSan, TSan). They are not yet part of the default
#   run: their cost and their false-positive rate on a fresh machine are not measured yet.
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
if [ -n "${TVIV_FULL_CHECK:-}" ]; then
  start=$SECONDS
  scripts/fuzz-smoke.sh
  echo "tviv: fuzz smoke took $((SECONDS - start)) s" >&2
  start=$SECONDS
  scripts/sanitize-tests.sh
  echo "tviv: sanitizer passes took $((SECONDS - start)) s" >&2
fi
