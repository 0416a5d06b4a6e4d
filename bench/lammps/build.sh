#!/usr/bin/env bash
# Builds LAMMPS with the MACHDYN (Smooth Mach Dynamics) package into ${PREFIX:-/opt/lammps-smd}
# from Debian's source package (Debian's own `lammps` binary lacks MACHDYN), for the side-by-side
# speed reference of make bench (a). Needs root (apt) and ~10 min on 2 cores. Not part of the
# build or the tests.
set -euo pipefail
PREFIX=${PREFIX:-/opt/lammps-smd}
SRC=${SRC:-/opt/src}
if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
  cat > /etc/apt/sources.list.d/src.sources <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
fi
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends cmake g++ make \
  libeigen3-dev libopenmpi-dev openmpi-bin dpkg-dev
mkdir -p "$SRC" && cd "$SRC"
ls -d lammps-*/ > /dev/null 2>&1 || apt-get source lammps
SRCDIR=$(ls -d "$SRC"/lammps-*/ | head -1)
mkdir -p "$SRC/build-smd" && cd "$SRC/build-smd"
cmake "$SRCDIR/cmake" -D CMAKE_INSTALL_PREFIX="$PREFIX" -D PKG_MACHDYN=yes -D DOWNLOAD_EIGEN3=no \
  -D BUILD_MPI=yes -D BUILD_OMP=no -D CMAKE_BUILD_TYPE=Release -D CMAKE_CXX_FLAGS="-O3 -march=native"
make -j"$(nproc)"
make install
if [[ $("$PREFIX/bin/lmp" -h) == *MACHDYN* ]]; then
  echo "built $PREFIX/bin/lmp with MACHDYN"
else
  echo "$PREFIX/bin/lmp lacks MACHDYN" >&2
  exit 1
fi
