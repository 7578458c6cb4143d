#!/bin/bash
# Configure and build the plugin (and its tests) for one host into build/<host>.
# Usage: tools/build-plugin.sh pypi|debian [extra cmake args]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
host=$1; shift
. "$CACHE/hosts.env"
bdir=${TLSPH_BUILD_DIR:-$ROOT/build/$host}
case $host in
  pypi) args=(-DCMAKE_CXX_COMPILER="$PYPI_CXX" -DLAMMPS_WHEEL_DIR="$PYPI_WHEEL_DIR"
              -DLAMMPS_PLUGIN_HEADER_DIR="$DEBIAN_SRC/src") ;;
  debian) args=(-DCMAKE_CXX_COMPILER="$DEBIAN_CXX" -DLAMMPS_SOURCE_DIR="$DEBIAN_SRC") ;;
  *) echo "unknown host '$host'" >&2; exit 2 ;;
esac
if [ ! -f "$bdir/build.ninja" ]; then
  cmake -S "$ROOT" -B "$bdir" -G Ninja -DTLSPH_HOST="$host" -DTLSPH_PYTHON="$PYPI_PYTHON" \
    "${args[@]}" "$@"
fi
ninja -C "$bdir"
