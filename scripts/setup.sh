#!/usr/bin/env bash
# Installs the Debian packages the suite needs; quick and silent when all are present.
# VTK: libvtk9-dev, or, where ParaView's Python (python3-paraview) is installed, ParaView's own
# VTK from paraview-dev: python3-paraview conflicts with python3-vtk9, which libvtk9-dev depends
# on (a hard Depends, not a Recommends), so the two cannot be installed side by side.
set -euo pipefail
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
VTK_PKG=libvtk9-dev
if installed python3-paraview; then
  VTK_PKG=paraview-dev
fi
PKGS=(cmake g++ make pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libhdf5-dev libhdf5-openmpi-dev hdf5-tools "$VTK_PKG" libeigen3-dev libcli11-dev libtomlplusplus-dev
      libgtest-dev libbenchmark-dev time libopenmpi-dev openmpi-bin)
# `setup.sh fuzz` adds what `make fuzz` needs: clang with libFuzzer and its OpenMP runtime.
if [[ ${1:-} == fuzz ]]; then PKGS+=(clang libclang-rt-dev libomp-dev); fi
missing=()
for p in "${PKGS[@]}"; do
  installed "$p" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $VTK_PKG == paraview-dev ]] && [[ " ${missing[*]} " == *" paraview-dev "* ]]; then
    echo "setup: python3-paraview is installed; it conflicts with python3-vtk9, which libvtk9-dev" \
         "needs, so the suite builds against ParaView's VTK (paraview-dev) instead"
  fi
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages and not root; run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  if ! apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
    echo "setup: apt-get could not install ${missing[*]}." >&2
    if [[ $VTK_PKG == libvtk9-dev ]]; then
      echo "setup: if ParaView's Python is what stands in the way: python3-paraview conflicts" \
           "with python3-vtk9 (a dependency of libvtk9-dev). To have both ParaView and the suite:" \
           "apt-get install python3-paraview paraview-dev (this removes libvtk9-dev and" \
           "python3-vtk9), then rm -rf build and make build again: setup.sh then uses" \
           "paraview-dev's VTK (README.md, 'ParaView')." >&2
    fi
    exit 1
  fi
fi
