#!/usr/bin/env bash
# Installs lvsim's build and postprocessing dependencies from Debian 12 packages.
# Idempotent: packages already present are left alone; needs root (or sudo).
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libsundials-dev libeigen3-dev libspectra-dev libsuitesparse-dev libcli11-dev
      libhdf5-dev hdf5-tools libtomlplusplus-dev googletest libgtest-dev libbenchmark-dev
      clang libclang-rt-14-dev ccache valgrind
      python3-h5py python3-numpy python3-matplotlib python3-xarray python3-h5netcdf python3-netcdf4
      python3-pandas python3-pytest python3-scipy)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
