#!/usr/bin/env bash
# Installs the Debian 12 packages the build, the tests and the examples need (as root).
set -euo pipefail
packages=(yade cmake g++ make dpkg-dev file libboost-python-dev libboost-numpy-dev libeigen3-dev libcgal-dev libgtest-dev libbenchmark-dev
          libpetsc-real-dev pkg-config mypy python3-numpy python3-pytest python3-vtk9 python3-mpi4py openmpi-bin)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi
