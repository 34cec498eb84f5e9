#!/usr/bin/env bash
# Installs the Debian 12 packages capflow needs to build, test and plot.
# Usage: sudo tools/install-deps.sh [--with-slurm]
set -euo pipefail

packages=(
  build-essential cmake ninja-build
  libopenmpi-dev openmpi-bin
  libhdf5-openmpi-dev hdf5-tools
  libeigen3-dev libmetis-dev
  libgtest-dev libgmock-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev
  python3-h5py python3-numpy python3-matplotlib python3-scipy
  clang-format
)
if [[ "${1:-}" == "--with-slurm" ]]; then
  packages+=(slurm-wlm munge)
fi

if [[ $(id -u) -ne 0 ]]; then
  exec sudo "$0" "$@"
fi
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${packages[@]}"
