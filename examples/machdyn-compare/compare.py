#!/usr/bin/env python3
"""Side-by-side run of the TLSPH plugin and MACHDYN (smd/tlsph) on one scene, in one binary.

The scene (in.block.tlsph and in.block.machdyn, same particles, material, support radius,
time step and loading): a 10 x 10 x 20 mm steel block (2000 particles, 1 mm spacing) whose
two end layers at each end move toward each other at 5 mm/ms each.

    compare.py [--host pypi|debian] [--np N] [--steps N] [--out DIR] [--var NAME=VALUE ...]
               [--png FILE]

Writes into --out: both runs' logs and outputs, compare.json (force-history RMS difference
relative to the peak force, peak and final forces, max plastic strain, final lateral extent
at mid-height, wall and loop times, the exact commands), compare.md (the same as a markdown
table) and a PNG plot of reaction force vs. displacement for both. The plugin runs from a
copy of build/HOST/tlsphplugin.so taken at the start (OUT/plugin/). The analysis functions
are also used by unittest/python/test_machdyn.py.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CODES = ("tlsph", "machdyn")
INITIAL_EXTENT = 9.0    # centre-to-centre width of the 10-particle cross-section [mm]


# ---------------------------------------------------------------- running

def run_code(code, outdir, host="pypi", np_ranks=1, variables=None, build=None, timeout=1800):
    """Run in.block.<code> in outdir with tools/lmp; return wall and loop time [s]."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    cmd = [str(ROOT / "tools" / "lmp"), "--host", host, "-np", str(np_ranks),
           "-in", str(HERE / f"in.block.{code}"), "-log", f"log.{code}.lammps",
           "-screen", "none"]
    for name, value in (variables or {}).items():
        cmd += ["-var", name, str(value)]
    env = dict(os.environ)
    if build:
        env["TLSPH_BUILD_DIR"] = str(build)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=outdir, env=env, capture_output=True, text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    log = (outdir / f"log.{code}.lammps")
    text = log.read_text() if log.exists() else ""
    if p.returncode != 0:
        raise RuntimeError(f"{code} run failed (rc {p.returncode}): {' '.join(cmd)}\n"
                           + (p.stdout + p.stderr + text)[-3000:])
    m = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    loop = float(m.group(1)) if m else float("nan")
    return {"command": " ".join(cmd), "cwd": str(outdir), "wall_s": wall, "loop_s": loop,
            "steps": int(m.group(3)) if m else None, "atoms": int(m.group(4)) if m else None}


# ---------------------------------------------------------------- analysis

def read_history(path):
    """time, displacement, reaction force, max plastic strain columns of force.<code>.dat."""
    rows = [[float(v) for v in l.split()] for l in Path(path).read_text().splitlines()
            if l.strip() and not l.startswith("#")]
    a = np.array(rows)
    return {"time": a[:, 0], "disp": a[:, 1], "force": a[:, 2], "epsmax": a[:, 3]}


def read_final(path):
    """Last snapshot of final.<code>.dump: id, x, y, z, plastic strain (sorted by id)."""
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    data = np.array([[float(v) for v in l.split()] for l in lines[start + 1:] if l.strip()])
    data = data[np.argsort(data[:, 0])]
    return {"id": data[:, 0], "x": data[:, 1], "y": data[:, 2], "z": data[:, 3],
            "epsp": data[:, 4]}


def lateral_extent(final, half_slab=1.0):
    """Mean of the x and y centre-to-centre widths of the particles within half_slab of the
    block's mid-height (the bulge of a barrelled block)."""
    zmid = 0.5 * (final["z"].min() + final["z"].max())
    sel = np.abs(final["z"] - zmid) <= half_slab
    wx = final["x"][sel].max() - final["x"][sel].min()
    wy = final["y"][sel].max() - final["y"][sel].min()
    return 0.5 * (wx + wy)


def rel(a, b):
    """Relative difference of a against the reference b."""
    if a == b:
        return 0.0
    return abs(a - b) / abs(b) if b != 0 else float("inf")


def analyse(outdir):
    """Metrics of both runs in outdir and their relative differences (MACHDYN = reference)."""
    outdir = Path(outdir)
    h = {c: read_history(outdir / f"force.{c}.dat") for c in CODES}
    fin = {c: read_final(outdir / f"final.{c}.dump") for c in CODES}
    n = min(len(h[c]["force"]) for c in CODES)
    ft, fm = h["tlsph"]["force"][:n], h["machdyn"]["force"][:n]
    peak = {c: float(np.max(h[c]["force"])) for c in CODES}
    res = {
        "samples": n,
        "final_displacement_mm": {c: float(h[c]["disp"][-1]) for c in CODES},
        "peak_force_kN": peak,
        "final_force_kN": {c: float(h[c]["force"][-1]) for c in CODES},
        "force_rms_diff_rel_peak": float(np.sqrt(np.mean((ft - fm) ** 2)) / peak["machdyn"]),
        "force_max_diff_rel_peak": float(np.max(np.abs(ft - fm)) / peak["machdyn"]),
        "max_plastic_strain": {c: float(fin[c]["epsp"].max()) for c in CODES},
        "mean_plastic_strain": {c: float(fin[c]["epsp"].mean()) for c in CODES},
        "lateral_extent_mm": {c: float(lateral_extent(fin[c])) for c in CODES},
        "height_mm": {c: float(fin[c]["z"].max() - fin[c]["z"].min()) for c in CODES},
    }
    res["bulge_mm"] = {c: res["lateral_extent_mm"][c] - INITIAL_EXTENT for c in CODES}
    res["rel_diff"] = {
        "peak_force": rel(peak["tlsph"], peak["machdyn"]),
        "final_force": rel(res["final_force_kN"]["tlsph"], res["final_force_kN"]["machdyn"]),
        "max_plastic_strain": rel(res["max_plastic_strain"]["tlsph"],
                                  res["max_plastic_strain"]["machdyn"]),
        "lateral_extent": rel(res["lateral_extent_mm"]["tlsph"],
                              res["lateral_extent_mm"]["machdyn"]),
        "bulge": rel(res["bulge_mm"]["tlsph"], res["bulge_mm"]["machdyn"]),
        "particle_positions_max_mm": float(np.max(np.abs(np.stack(
            [fin["tlsph"][k] - fin["machdyn"][k] for k in "xyz"])))),
    }
    return res, h


def plot(hist, png, title=""):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})
    style = {"tlsph": dict(color="C0", lw=2.0, label="TLSPH plugin (pair tlsph)"),
             "machdyn": dict(color="C3", lw=1.0, ls="--", label="MACHDYN (pair smd/tlsph)")}
    for c in CODES:
        ax.plot(hist[c]["disp"], hist[c]["force"], **style[c])
    ax.set_ylabel("reaction force [kN]")
    ax.set_title(title or "steel block, end layers pressed together at 2 x 5 mm/ms")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    n = min(len(hist[c]["force"]) for c in CODES)
    ax2.plot(hist["machdyn"]["disp"][:n],
             hist["tlsph"]["force"][:n] - hist["machdyn"]["force"][:n], color="k", lw=0.8)
    ax2.set_xlabel("end displacement (sum of both ends) [mm]")
    ax2.set_ylabel("plugin - MACHDYN [kN]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    Path(png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def markdown(res):
    """The comparison as a markdown table (also written as compare.md)."""
    d = res["rel_diff"]
    rows = [("peak reaction force [kN]", "peak_force_kN", d["peak_force"], "{:.4f}"),
            ("final reaction force [kN]", "final_force_kN", d["final_force"], "{:.4f}"),
            ("max plastic strain", "max_plastic_strain", d["max_plastic_strain"], "{:.5f}"),
            ("mean plastic strain", "mean_plastic_strain",
             rel(res["mean_plastic_strain"]["tlsph"], res["mean_plastic_strain"]["machdyn"]),
             "{:.5f}"),
            ("lateral extent at mid-height [mm]", "lateral_extent_mm", d["lateral_extent"],
             "{:.5f}"),
            ("bulge (extent - 9 mm) [mm]", "bulge_mm", d["bulge"], "{:.5f}")]
    out = ["| quantity | plugin | MACHDYN | relative difference |", "|---|---:|---:|---:|"]
    for label, key, r, f in rows:
        out.append(f"| {label} | {f.format(res[key]['tlsph'])} | "
                   f"{f.format(res[key]['machdyn'])} | {r:.1e} |")
    out.append(f"| force history: RMS difference / peak | | | "
               f"{res['force_rms_diff_rel_peak']:.1e} |")
    out.append(f"| force history: max difference / peak | | | "
               f"{res['force_max_diff_rel_peak']:.1e} |")
    out.append(f"| largest particle position difference [mm] | | | "
               f"{d['particle_positions_max_mm']:.1e} |")
    if "loop_s" in res:
        out.append(f"| loop time [s] ({res['ranks']} rank) | {res['loop_s']['tlsph']:.2f} | "
                   f"{res['loop_s']['machdyn']:.2f} | |")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--host", default="pypi", choices=["pypi", "debian"])
    ap.add_argument("--np", type=int, default=1, help="MPI ranks for each run")
    ap.add_argument("--steps", type=int, default=None, help="time steps (input default 6000)")
    ap.add_argument("--out", default=None, help="output dir (default build/machdyn-compare/HOST)")
    ap.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                    help="input variable for both runs, e.g. --var q1=1.0 (repeatable)")
    ap.add_argument("--png", default=None, help="plot file (default OUT/machdyn-compare-force.png)")
    ap.add_argument("--analyse-only", action="store_true", help="reuse the outputs in --out")
    a = ap.parse_args(argv)

    out = Path(a.out or ROOT / "build" / "machdyn-compare" / a.host).resolve()
    variables = dict(v.split("=", 1) for v in a.var)
    if a.steps:
        variables["steps"] = a.steps
    runs = {}
    build = None
    if not a.analyse_only:
        # run a snapshot of the plugin binary, immune to rebuilds during the runs
        src = ROOT / "build" / a.host / "tlsphplugin.so"
        build = out / "plugin"
        build.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, build / "tlsphplugin.so")
        for c in CODES:
            print(f"running {c} on host {a.host} ({a.np} rank(s)) in {out} ...", flush=True)
            runs[c] = run_code(c, out, a.host, a.np, variables, build=build)
    res, hist = analyse(out)
    res["host"] = a.host
    res["ranks"] = a.np
    res["variables"] = variables
    if runs:
        res["runs"] = runs
        res["wall_s"] = {c: runs[c]["wall_s"] for c in CODES}
        res["loop_s"] = {c: runs[c]["loop_s"] for c in CODES}
    png = Path(a.png) if a.png else out / "machdyn-compare-force.png"
    plot(hist, png)
    res["plot"] = str(png)
    (out / "compare.json").write_text(json.dumps(res, indent=2) + "\n")
    (out / "compare.md").write_text(markdown(res))

    print(f"\n{'quantity':32s} {'plugin':>12s} {'MACHDYN':>12s} {'rel. diff':>10s}")
    rows = [("peak force [kN]", "peak_force_kN", "peak_force"),
            ("final force [kN]", "final_force_kN", "final_force"),
            ("max plastic strain", "max_plastic_strain", "max_plastic_strain"),
            ("lateral extent mid-height [mm]", "lateral_extent_mm", "lateral_extent"),
            ("bulge [mm]", "bulge_mm", "bulge")]
    for label, key, rkey in rows:
        print(f"{label:32s} {res[key]['tlsph']:12.6g} {res[key]['machdyn']:12.6g} "
              f"{res['rel_diff'][rkey]:10.2e}")
    print(f"{'force history RMS diff / peak':32s} {res['force_rms_diff_rel_peak']:12.3e}")
    if runs:
        print(f"{'loop time [s]':32s} {res['loop_s']['tlsph']:12.3f} {res['loop_s']['machdyn']:12.3f}")
    print(f"\nwrote {out / 'compare.json'} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
