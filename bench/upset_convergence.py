"""Resolution study of upsetting to half height: does the force error of the squat cylinder
shrink with the particle spacing l0?

The scene of unittest/python/test_die_upsetting.py (cylinder radius 6 mm, height 6 mm,
steel sigma = 0.5 + 0.002 eps GPa, flat STL dies, the upper one at 20 m/s,
`fix tlsph/die ... surface yes`, `fix tlsph/reset up 0.25` unless --up or --no-resets, cfl
0.3, pair_style tlsph's cut_factor 1.5 unless --cut-factor) with the
forging settings (viscosity 0.6 switch, hourglass 1, consistency 0.3), run to 50 % height reduction
at each l0 and friction coefficient mu. The die force F is compared at 10-50 % reduction
with F_ref = ratio(reduction) sigma(ln(h0/h)) A0 h0 / h, A0 = particles per layer x l0^2:
ratio from the axisymmetric rigid-plastic finite-element solution of
bench/upset_reference.json (ratio_quoted, cap false; its mu 0 rows are 1, the exact force).
Writes OUT/upset_convergence.json (F / F_ref - 1 at 10-50 % reduction, the reductions at
which the reference was reset, the wall and CPU time of each run) and prints a markdown table.

    TLSPH_BUILD_DIR=... python bench/upset_convergence.py --l0 0.75 0.5 --mu 0.3 0 --out /tmp/uc
    ... --no-resets --cut-factor 3     (the reference kept: bonds stretch to 2-3 supports)
"""
import argparse
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "unittest" / "python"))
import stlgen                                   # noqa: E402
from conftest import STEEL, lmp                 # noqa: E402

RADIUS, HEIGHT, SPEED, STROKE = 6.0, 6.0, 20.0, 3.1
SIGMA_Y, H = 0.5, 0.002
METHOD = "viscosity 0.6 0.0 switch hourglass 1 consistency 0.3"
REDUCTIONS = (0.10, 0.15, 0.20, 0.30, 0.40, 0.50)


def scene(l0, mu, up, cut=1.5):
    """up None: no reference resets"""
    # steps: about 1400 per mm of stroke at l0 0.75 (the test's 1800 for 1.3 mm), scaled with
    # 1/l0 and doubled; fix halt ends the run just past 50 % reduction
    steps = int(2 * 1400 * STROKE * 0.75 / l0)
    every = max(1, round(10 * 0.75 / l0))       # force averaged over the same time at every l0
    die = f"stiffness 80 damping 0.5 friction {mu} surface yes"
    return f"""
units si
atom_style atomic
atom_modify map array
comm_modify vel yes
boundary s s s
lattice sc {l0}
region box block -12 12 -12 12 -1 {HEIGHT + 1} units box
create_box 1 box
region cyl cylinder z 0 0 {RADIUS} -0.01 {HEIGHT - l0 + 0.01} units box
create_atoms 1 region cyl
displace_atoms all move 0 0 {l0 / 2} units box
mass 1 {7.7e-6 * l0 ** 3}
pair_style tlsph cut_factor {cut}
pair_coeff 1 1 {STEEL} skr 2.01 strength j2 {SIGMA_Y} {H} {METHOD}
fix state all tlsph/state
fix low all tlsph/die plane.stl {die}
fix top all tlsph/die plane.stl translate 0 0 {HEIGHT} {die} velocity 0 0 -{SPEED} stroke {STROKE}
fix int all tlsph/integrate cfl 0.3
{"" if up is None else f"fix reset all tlsph/reset up {up}"}
variable nr equal {0 if up is None else "f_reset[1]"}
variable h equal {HEIGHT}+f_top[6]
variable F equal f_top[3]
fix avg all ave/time {every} 10 {10 * every} v_h v_F
fix p all print {10 * every} "$(f_avg[1]:%.12g) $(f_avg[2]:%.12g) $(v_nr)" file force.txt screen no
fix stop all halt {10 * every} v_h <= {0.49 * HEIGHT:.4g} error continue
thermo 1000
run {steps}
write_dump all custom final.dump id x y z
"""


def fe_solution(mu):
    """(reduction, F h / (sigma V)) of bench/upset_reference.json at mu, from 0; None if
    there is none"""
    ref = json.loads((ROOT / "bench" / "upset_reference.json").read_text())["table"]
    rows = [r for r in ref if r["mu"] == mu and not r["cap"]]
    if not rows:
        return None
    return (np.r_[0.0, [r["reduction"] for r in rows]],
            np.r_[1.0, [r["ratio_quoted"] for r in rows]])


def measure(l0, mu, up, work, fe, cut=1.5):
    work.mkdir(parents=True, exist_ok=True)
    stlgen.write_binary(work / "plane.stl", stlgen.plane(half=20.0, n=4))
    t, cpu = time.time(), resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
    run = lmp(scene(l0, mu, up, cut), work, timeout=4 * 3600)
    wall, cpu = time.time() - t, resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - cpu
    n = int(next(l.split()[1] for l in run.out.splitlines() if l.startswith("Created")
                 and l.split()[-1] == "atoms"))
    layers = int(round(HEIGHT / l0))
    A0 = n / layers * l0 ** 2
    h, F, resets = np.loadtxt(work / "force.txt")[1:].T
    red = 1 - h / HEIGHT
    err = F / (np.interp(red, *fe) * (SIGMA_Y + H * np.log(HEIGHT / h)) * A0 * HEIGHT / h) - 1
    return dict(l0=l0, mu=mu, up=up, cut_factor=cut, particles=n, layers=layers, wall_s=round(wall, 1),
                cpu_s=round(cpu, 1),
                max_reduction=float(red.max()),
                reset_at=[round(float(r), 3) for r in red[1:][np.diff(resets) > 0]],
                error={f"{r:.2f}": float(np.interp(r, red, err)) if r <= red.max() else None
                       for r in REDUCTIONS})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--l0", type=float, nargs="+", default=[0.75, 0.5])
    ap.add_argument("--mu", type=float, nargs="+", default=[0.3, 0.0])
    ap.add_argument("--up", type=float, default=0.25, help="fix tlsph/reset threshold")
    ap.add_argument("--no-resets", action="store_true", help="no fix tlsph/reset")
    ap.add_argument("--cut-factor", type=float, default=1.5, help="pair_style tlsph cut_factor")
    ap.add_argument("--out", type=Path, default=Path("/tmp/upset_convergence"))
    args = ap.parse_args()
    results = []
    for mu in args.mu:
        fe = fe_solution(mu)
        if fe is None:
            sys.exit(f"no finite-element solution for mu {mu}")
        for l0 in args.l0:
            up = None if args.no_resets else args.up
            results.append(measure(l0, mu, up, args.out / f"l0_{l0}_mu_{mu}", fe,
                                   args.cut_factor))
            (args.out / "upset_convergence.json").write_text(json.dumps(results, indent=1))
    print("| l0 | mu | particles | " + " | ".join(f"{r:.0%}" for r in REDUCTIONS)
          + " | wall s | CPU s |")
    print("|---:|---:|---:|" + "---:|" * (len(REDUCTIONS) + 2))
    for r in results:
        cells = ["-" if e is None else f"{100 * e:+.1f} %" for e in r["error"].values()]
        print(f"| {r['l0']} | {r['mu']} | {r['particles']} | " + " | ".join(cells)
              + f" | {r['wall_s']:.0f} | {r['cpu_s']:.0f} |")


if __name__ == "__main__":
    main()
