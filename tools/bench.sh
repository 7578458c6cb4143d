#!/bin/bash
# make bench: the plugin against MACHDYN in the same LAMMPS binary (bench/bench.py), on every
# host with a plugin build; writes build/bench/summary.json and prints a short table.
# Extra arguments go to bench.py, e.g. --hosts pypi, --reps 5, --write-doc --run (also
# regenerates doc/performance.md from the new summary).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
python=python3
if [ -f "$CACHE/hosts.env" ]; then
  # shellcheck disable=SC1091
  . "$CACHE/hosts.env"
  python=${PYPI_PYTHON:-python3}
fi
exec "$python" "$ROOT/bench/bench.py" "$@"
