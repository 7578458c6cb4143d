#!/bin/bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of the plugin (build/sanitize-<host>),
# its GoogleTest unit tests, the STL fuzz test, and a short forging-like prefix (a steel
# billet upset between two STL dies with friction, plasticity, viscosity, hourglass control,
# resets and self-contact, 200 steps, 1 and 2 MPI ranks) run by the host's stock lmp with the
# sanitized plugin. The stock lmp is not instrumented, so the ASan runtime is preloaded
# (LD_PRELOAD of the compiler's libasan and libubsan). Fails on any sanitizer report.
# Usage: tools/sanitize.sh [pypi|debian]   (make sanitize)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${TLSPH_CACHE:-$HOME/.cache/tlsph}
host=${1:-pypi}
. "$CACHE/hosts.env"
bdir=$ROOT/build/sanitize-$host
TLSPH_BUILD_DIR=$bdir "$ROOT/tools/build-plugin.sh" "$host" -DTLSPH_SANITIZE=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1
ctest --test-dir "$bdir" -R '^(gtest\.|fuzz\.)' --output-on-failure

run=$bdir/prefix
rm -rf "$run"; mkdir -p "$run"
"$PYPI_PYTHON" - "$run" "$ROOT/unittest/python" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
import stlgen
stlgen.write_binary(sys.argv[1] + "/plane.stl", stlgen.plane(half=20.0, n=4))
PY
cat > "$run/in.prefix" <<'LMP'
units si
boundary f f f
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block -4 12 -4 12 -2 12
create_box 1 box
region billet cylinder z 4 4 3.6 0 7.9
create_atoms 1 region billet
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10
fix state all tlsph/state
fix low all tlsph/die plane.stl translate 0 0 -0.5 stiffness 80 friction 0.2 damping 0.2
fix top all tlsph/die plane.stl translate 0 0 7.5 stiffness 80 friction 0.2 damping 0.2 velocity 0 0 -40 vtp 100 top
fix reset all tlsph/reset up 0.05
fix sc all tlsph/selfcontact stiffness 80
fix int all tlsph/integrate cfl 0.3
compute en all tlsph/energy
compute s all tlsph/stress
compute e all tlsph/strain log total
compute F all tlsph/defgrad total
compute el all tlsph/ellipsoid
compute hg all tlsph/hgerror
compute d all tlsph/damage
thermo_style custom step time f_top[3] f_top[6] f_top[13] f_reset[1] c_en[*]
thermo 50
dump d all custom 100 d.*.dump id x y z c_s[7] c_e[7] c_F[10] c_el[1] c_hg c_d f_state[12]
run 200
write_restart end.restart
LMP
status=0
for np in 1 2; do
  ( cd "$run" && LD_PRELOAD="$(g++ -print-file-name=libasan.so):$(g++ -print-file-name=libubsan.so)" \
      TLSPH_BUILD_DIR=$bdir "$ROOT/tools/lmp" --host "$host" -np $np -in in.prefix \
      -log log.np$np > out.np$np 2>&1 ) || status=$?
  if grep -qE "AddressSanitizer|runtime error:|LeakSanitizer" "$run/out.np$np" || [ "$status" != 0 ]; then
    echo "sanitize: the prefix on $np rank(s) failed (exit $status):"; tail -40 "$run/out.np$np"; exit 1
  fi
  grep -q "Loop time of" "$run/out.np$np" || { echo "sanitize: no run on $np rank(s)"; exit 1; }
  echo "sanitize: prefix on $np rank(s) clean ($(grep -c . "$run/out.np$np") lines of output)"
done
echo "sanitize: host $host clean (GoogleTest, fuzz.stl, forging prefix on 1 and 2 ranks)"
