#!/bin/bash
# make demo: the upsetting example end to end on the pypi host (2 MPI ranks), then the
# force-stroke plot. Until the forging cases land this is the main TLSPH example.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
. "$CACHE/hosts.env"
out=$ROOT/build/demo
mkdir -p "$out"
cd "$out"
"$ROOT/tools/lmp" --host pypi -np 2 -in "$ROOT/examples/upsetting/in.upsetting" \
  -var out "$out" -log "$out/log.lammps" | grep -E "^ +[0-9]+ |upsetting done|ERROR"
"$PYPI_PYTHON" "$ROOT/examples/upsetting/plot.py" "$out"
cat <<MSG

Demo output in $out:
  upsetting.dump     OVITO-ready particles (grain ellipsoids, stress, strain, det F, plastic strain)
  force_stroke.csv   press force (kN) against stroke (mm)
  force_stroke.png   its plot
  log.lammps         the LAMMPS log
Open the dump in OVITO: ovito $out/upsetting.dump
MSG
