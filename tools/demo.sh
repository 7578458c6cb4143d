#!/bin/bash
# make demo: the quick seamless-pipe forging case (examples/forging/pipe, reverse extrusion
# of a steel billet) end to end on the pypi host with 2 MPI ranks: dies, LAMMPS run,
# force-displacement CSV and plot, summary.json. Then the upsetting example as a second,
# smaller one. Set TLSPH_DEMO_SKIP_UPSETTING=1 to run the pipe only.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
. "$CACHE/hosts.env"
out=$ROOT/build/demo
pipe=$out/pipe
mkdir -p "$pipe"

echo "=== seamless pipe by reverse extrusion (quick resolution, 2 MPI ranks, pypi host) ==="
"$PYPI_PYTHON" "$ROOT/examples/forging/run_case.py" pipe --res quick --host pypi -np 2 --out "$pipe"

if [ "${TLSPH_DEMO_SKIP_UPSETTING:-0}" != 1 ]; then
  echo
  echo "=== upsetting of a steel billet between platens (2 MPI ranks, pypi host) ==="
  cd "$out"
  "$ROOT/tools/lmp" --host pypi -np 2 -in "$ROOT/examples/upsetting/in.upsetting" \
    -var out "$out" -log "$out/log.lammps" | grep -E "^ +[0-9]+ |upsetting done|ERROR"
  "$PYPI_PYTHON" "$ROOT/examples/upsetting/plot.py" "$out"
fi

cat <<MSG

Demo output:
  $pipe/
    pipe.dump          OVITO-ready particles: grain ellipsoids, stress, cumulative strain,
                       det F, plastic strain and rate, partners, velocity
    container.*.vtp, punch.*.vtp   die surfaces with the contact map (pressure, contact)
    container.stl, punch.stl       the generated dies
    force_stroke.csv   punch force (kN), stroke (mm), energies, resets, fill per row
    force_stroke.png   force vs punch displacement
    summary.json       peak force, resets, die fill, flash, max plastic strain,
                       max |det F - 1|, kinetic/internal energy, wall time, command
    log.lammps         the LAMMPS log
  $out/ (upsetting): upsetting.dump, force_stroke.csv, force_stroke.png, log.lammps
Open in OVITO: ovito $pipe/pipe.dump   (section pictures: examples/forging/render.py pipe --out $pipe)
MSG
