#!/bin/bash
# Set up the two stock LAMMPS hosts the plugin is built and tested against, in a cache
# directory outside the clone (reused by later runs): TLSPH_CACHE, default ~/.cache/tlsph.
#   pypi:   a virtual environment with the pinned lammps and mpich wheels (nothing rebuilt)
#   debian: LAMMPS from Debian's source package lammps 20250204+dfsg.1-2 (sha256-verified),
#           built with CMake, Ninja, Open MPI and Eigen from Debian, PLUGIN and MACHDYN on
# Writes $TLSPH_CACHE/hosts.env, which tools/lmp, the Makefile and the tests read.
# Usage: tools/setup-hosts.sh [pypi] [debian]   (default: both)
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
mkdir -p "$CACHE"
hosts=("$@")
[ ${#hosts[@]} -eq 0 ] && hosts=(pypi debian)

DEB_VERSION=20250204+dfsg.1-2
DEB_ORIG=lammps_20250204+dfsg.1.orig.tar.xz
DEB_SHA256=3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7
DEB_TREE=lammps-4Feb2025
APT_PACKAGES="cmake ninja-build g++ make xz-utils dpkg-dev python3-venv libopenmpi-dev openmpi-bin
  libeigen3-dev libgtest-dev libvulkan1 mesa-vulkan-drivers"

log() { echo "[setup-hosts] $*"; }

install_apt() {
  local missing=()
  for p in $APT_PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
  fi
}

setup_pypi() {
  local venv=$CACHE/venv-pypi req=$ROOT/tools/requirements-pypi.txt
  local stamp=$venv/.tlsph-requirements
  if [ ! -f "$stamp" ] || ! cmp -s "$req" "$stamp"; then
    log "creating $venv from $req"
    rm -rf "$venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q --upgrade pip
    "$venv/bin/pip" install -q -r "$req"
    cp "$req" "$stamp"
  fi
  local pkg
  pkg=$("$venv/bin/python" -c "import os, lammps; print(os.path.dirname(lammps.__file__))" \
        2>/dev/null || true)
  # the wheel's module checks its library version on import; locate it without importing
  [ -n "$pkg" ] || pkg=$(echo "$venv"/lib/python3*/site-packages/lammps)
  cat > "$CACHE/hosts-pypi.env" <<EOF
PYPI_VENV=$venv
PYPI_PYTHON=$venv/bin/python
PYPI_WHEEL_DIR=$pkg
PYPI_LMP=$pkg/lmp
PYPI_LIBDIR=$venv/lib
PYPI_MPIEXEC=$venv/bin/mpiexec
PYPI_CXX=$venv/bin/mpicxx
EOF
}

# apt has no deb-src entries by default: derive one for trixie from the existing sources
add_deb_src() {
  local f=/etc/apt/sources.list.d/tlsph-trixie-src.sources
  [ -f "$f" ] && return 0
  local uri
  uri=$(grep -h -m1 '^URIs:' /etc/apt/sources.list.d/debian.sources 2>/dev/null | awk '{print $2}')
  [ -n "$uri" ] || uri=$(awk '/^deb /{print $2; exit}' /etc/apt/sources.list)
  log "adding deb-src for trixie from $uri"
  cat > "$f" <<EOF
Types: deb-src
URIs: $uri
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  apt-get update -q
}

# the Debian source tree: the debian host is built from it, and it provides lammpsplugin.h,
# the one header the wheel lacks, to the pypi host's plugin build
setup_debian_source() {
  local src=$CACHE/debian-src
  mkdir -p "$src"
  if [ ! -f "$src/$DEB_TREE/src/version.h" ]; then
    if [ ! -f "$src/$DEB_ORIG" ]; then
      add_deb_src
      # the .dsc is not served on every mirror while the orig tarball is: download only,
      # and verify the checksum ourselves
      (cd "$src" && apt-get source --download-only "lammps=$DEB_VERSION" || true)
    fi
    [ -f "$src/$DEB_ORIG" ] || { echo "could not download $DEB_ORIG" >&2; exit 1; }
    echo "$DEB_SHA256  $src/$DEB_ORIG" | sha256sum -c --quiet - ||
      { echo "sha256 mismatch for $DEB_ORIG" >&2; exit 1; }
    log "unpacking $DEB_ORIG"
    tar -C "$src" -xf "$src/$DEB_ORIG"
  fi
  echo "DEBIAN_SRC=$src/$DEB_TREE" > "$CACHE/hosts-source.env"
}

setup_debian() {
  local src=$CACHE/debian-src build=$CACHE/debian-build
  if [ ! -x "$build/lmp" ] || [ ! -f "$build/liblammps.so" ]; then
    log "building LAMMPS $DEB_VERSION in $build (PLUGIN, MACHDYN, shared, Open MPI)"
    cmake -S "$src/$DEB_TREE/cmake" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off -DLAMMPS_EXCEPTIONS=on \
      -DPKG_PLUGIN=on -DPKG_MACHDYN=on -DDOWNLOAD_EIGEN3=off -DCMAKE_CXX_COMPILER=mpicxx > "$build.cmake.log"
    ninja -C "$build" -j "$(nproc)" lmp > "$build.ninja.log" ||
      { tail -30 "$build.ninja.log"; exit 1; }
  fi
  cat > "$CACHE/hosts-debian.env" <<EOF
DEBIAN_LMP=$build/lmp
DEBIAN_LIBDIR=$build
DEBIAN_PYTHONPATH=$src/$DEB_TREE/python
DEBIAN_MPIEXEC=mpirun
DEBIAN_CXX=mpicxx
EOF
}

install_apt
setup_debian_source
for h in "${hosts[@]}"; do
  case $h in
    pypi) setup_pypi ;;
    debian) setup_debian ;;
    *) echo "unknown host '$h' (expected pypi or debian)" >&2; exit 2 ;;
  esac
done
cat "$CACHE"/hosts-*.env > "$CACHE/hosts.env"
log "hosts ready: $CACHE/hosts.env"
