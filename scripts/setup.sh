#!/usr/bin/env bash
# Installs the Debian packages the suite needs; quick and silent when all are present.
set -euo pipefail
PKGS=(cmake g++ make pkg-config libcgal-dev libgmp-dev libmpfr-dev libboost-dev
      libhdf5-dev hdf5-tools libvtk9-dev libeigen3-dev libcli11-dev libtomlplusplus-dev
      libgtest-dev libbenchmark-dev time libopenmpi-dev openmpi-bin)
# `setup.sh fuzz` adds what `make fuzz` needs: clang with libFuzzer and its OpenMP runtime.
if [[ ${1:-} == fuzz ]]; then PKGS+=(clang libclang-rt-dev libomp-dev); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages and not root; run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
