#!/usr/bin/env bash
# The full test suite: install what is missing, build, run ctest. Real data is read from
# TVIV_DATA_DIR (default ../shared/data); tests that need it skip where it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh ${TVIV_DATA_DIR:+-DTVIV_DATA_DIR="$TVIV_DATA_DIR"}
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs" --timeout 600
