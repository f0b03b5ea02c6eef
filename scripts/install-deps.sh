#!/usr/bin/env bash
# Installs the Debian packages tviv builds with, if any is missing. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libcgal-dev libeigen3-dev libgmp-dev libmpfr-dev
  libtet1.5-dev libglm-dev libosmesa6-dev libtbb-dev libcli11-dev nlohmann-json3-dev
  zlib1g-dev libpng-dev libpugixml-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  clang libclang-rt-14-dev
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest
  openmpi-bin libopenmpi-dev
  python3-paraview  # pvpython: the ParaView plugin's test (python/paraview/)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "tviv: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
