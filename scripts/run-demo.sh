#!/usr/bin/env bash
# The main job on the embedded default data: install what is missing, build, run `tviv demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/tviv demo -o build/demo
