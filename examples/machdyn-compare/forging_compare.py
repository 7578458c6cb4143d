#!/usr/bin/env python3
"""Forging scenes run with the TLSPH plugin and with MACHDYN (smd/tlsph) in one binary.

    forging_compare.py upset [--l0 1.0] [--stroke 3.0] [--analyse-only] [--no-doc]
    forging_compare.py pipe  [--stroke 11.0] [--cpu-limit S] [--analyse-only] [--no-doc]
    forging_compare.py doc   (rewrite doc/machdyn-forging.md from the existing compare.json)

upset: a steel block (paper Table 2 steel) compressed without friction between a fixed flat
lower die and a flat upper die moving down, both STL planes: plugin (two fix tlsph/die) and
MACHDYN (fix smd/wall_surface + pair smd/tri_surface + fix smd/move_tri_surf), same
particles, dies, die motion and time step; compared with the analytic frictionless force
F = sigma_y(eps) A0 h0/h.

pipe: the quick seamless-pipe case (examples/forging/pipe) in MACHDYN, same billet lattice,
container and punch surfaces (the polygons of examples/forging/pipe/case.py, remeshed
into small triangles and written as ASCII STL for smd/wall_surface), punch speed profile as the plugin
(a staircase of it), no friction, no reference update. It runs until the stroke, a LAMMPS
error, or --cpu-limit seconds of CPU time; compared with the plugin's reference run in
build/forging/pipe-quick (force_stroke.csv, summary.json), which this script does not run.

Outputs: build/machdyn-compare/<case>/ (logs, force histories, compare.json, compare.md),
doc/img/machdyn-<case>-force.png, and the generated tables in doc/machdyn-forging.md
(between <!-- BEGIN CASE --> and <!-- END CASE --> markers). Runs use 1 MPI rank and the
plugin from $TLSPH_BUILD_DIR (default build/snap/pypi).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
OUT = ROOT / "build" / "machdyn-compare"
DOC = ROOT / "doc" / "machdyn-forging.md"
IMG = ROOT / "doc" / "img"
SIGY, HARD = 0.5, 0.002            # paper Table 2 steel, J2 with linear hardening [GPa]
COLS = ["step", "time", "stroke", "F_die", "F_die_lower", "F_stress", "epsmax", "Jmin", "Jmax"]


# ---------------------------------------------------------------- geometry

def write_ascii_stl(path, vertices, faces, name="die"):
    """ASCII STL in the exact layout fix smd/wall_surface parses (it reads ASCII only):
    'facet normal nx ny nz', 'outer loop', three 'vertex', 'endloop', 'endfacet'."""
    v = np.asarray(vertices, float)
    f = np.asarray(faces, int)
    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    out = [f"solid {name}"]
    for t, nn in zip(tri, n):
        out.append(f"  facet normal {nn[0]:.9e} {nn[1]:.9e} {nn[2]:.9e}")
        out.append("    outer loop")
        for p in t:
            out.append(f"      vertex {p[0]:.9e} {p[1]:.9e} {p[2]:.9e}")
        out.append("    endloop")
        out.append("  endfacet")
    out.append(f"endsolid {name}")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(out) + "\n")
    return len(f)


def plane(z, half, cell):
    """Square plane z = const, [-half, half]^2, split into cell x cell squares of 2 triangles."""
    n = int(round(2 * half / cell))
    g = np.linspace(-half, half, n + 1)
    X, Y = np.meshgrid(g, g, indexing="ij")
    v = np.c_[X.ravel(), Y.ravel(), np.full(X.size, z)]
    idx = lambda i, j: i * (n + 1) + j
    f = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            f += [(a, b, c), (a, c, d)]
    return v, np.array(f)


def upset_dies(outdir, H, half=15.0, cell=1.0):
    outdir.mkdir(parents=True, exist_ok=True)
    n1 = write_ascii_stl(outdir / "lower.stl", *plane(0.0, half, cell), name="lower")
    n2 = write_ascii_stl(outdir / "upper.stl", *plane(H, half, cell), name="upper")
    return {"lower": n1, "upper": n2, "cell_mm": cell, "half_width_mm": half}


def revolve_surface(profile_rz, segments, max_edge, z0=0.0):
    """Open surface of revolution about z of an (r, z) polyline, vertex rings at the angles
    2 pi j / segments, each profile segment split into pieces <= max_edge: a structured
    mesh of small triangles (degenerate ones at r = 0 dropped)."""
    pr = [np.asarray(profile_rz[0], float)]
    for a, b in zip(profile_rz[:-1], profile_rz[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / max_edge - 1e-9)))
        pr += [a + (b - a) * k / n for k in range(1, n + 1)]
    pr = np.array(pr)
    th = 2 * np.pi * np.arange(segments) / segments
    v = np.array([(r * np.cos(t), r * np.sin(t), z + z0) for r, z in pr for t in th])
    f = []
    for i in range(len(pr) - 1):
        for j in range(segments):
            a, b = i * segments + j, i * segments + (j + 1) % segments
            c, d = a + segments, b + segments
            if pr[i, 0] > 1e-12:
                f.append((a, b, d))
            if pr[i + 1, 0] > 1e-12:
                f.append((a, d, c))
    return v, np.array(f)


def pipe_dies(outdir, l0, max_edge, crop=24.0):
    """The plugin's container and punch (examples/forging/pipe/case.py make_dies, binary STL,
    for reference) and, for MACHDYN, the same surfaces of revolution (same polygons: 128
    segments for the container, 96 and the same nose profile for the punch) as structured
    meshes of triangles with edges <= max_edge along the profile, as ASCII STL. The punch
    shank is cut `crop` mm above the nose (billet material never rises that high: at the
    full stroke it reaches the container rim, 20.7 mm above the nose). Returns the face
    counts and the largest distance of MACHDYN's vertices from the plugin's surfaces."""
    sys.path[:0] = [str(ROOT / "examples" / "forging"), str(ROOT / "examples" / "forging" / "pipe")]
    import trimesh
    import case
    outdir.mkdir(parents=True, exist_ok=True)
    meshes = case.make_dies(outdir, l0)           # writes outdir/container.stl, punch.stl
    hb = case.vars_for(l0)["HB"]
    a = np.linspace(0, np.pi / 2, 9)
    nose = np.c_[case.RP - case.RNOSE + case.RNOSE * np.sin(a), case.RNOSE - case.RNOSE * np.cos(a)]
    punch = np.vstack([[0, 0], nose, [case.RP, crop]])
    cont = [[0, 0], [case.RC, 0], [case.RC, case.HC]]
    ours = {"container": revolve_surface(cont, 128, max_edge),
            "punch": revolve_surface(punch, 96, max_edge, z0=hb + 2 * case.GAP)}
    info = {"vars": case.vars_for(l0), "max_edge_mm": max_edge, "punch_crop_mm": crop}
    for name, m in meshes.items():
        v, f = ours[name]
        # same polygon: the plugin's vertices on the outer radius (container wall, punch
        # shank) lie on our regular polygon with vertices at the angles 2 pi j / nseg
        nseg, R = (128, case.RC) if name == "container" else (96, case.RP)
        pv = np.asarray(m.vertices)
        r = np.hypot(pv[:, 0], pv[:, 1])
        th = np.mod(np.arctan2(pv[:, 1], pv[:, 0]), 2 * np.pi)
        step = 2 * np.pi / nseg
        dlt = th - (np.floor(th / step) + 0.5) * step
        sel = r > R - 1e-4
        off = np.abs(r[sel] - R * np.cos(step / 2) / np.cos(dlt[sel]))
        info[name] = {"faces_plugin": int(len(m.faces)),
                      "faces_machdyn": write_ascii_stl(outdir / f"{name}.ascii.stl", v, f, name),
                      "plugin_wall_vertices_off_our_polygon_max_mm": float(off.max())}
    return info


# ---------------------------------------------------------------- running

def lmp_run(infile, cwd, variables, log, timeout):
    build = os.environ.get("TLSPH_BUILD_DIR", str(ROOT / "build" / "snap" / "pypi"))
    cmd = [str(ROOT / "tools" / "lmp"), "--host", "pypi", "-np", "1", "-in", str(infile),
           "-log", log, "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ, TLSPH_BUILD_DIR=build)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
        rc = p.returncode
        tail = (p.stdout + p.stderr)[-2000:]
    except subprocess.TimeoutExpired:
        rc, tail = "timeout", ""
    wall = time.perf_counter() - t0
    shown = " ".join(c if c.startswith("-") or "/" not in c else os.path.relpath(c, ROOT)
                     for c in cmd)
    return {"command": f"TLSPH_BUILD_DIR={os.path.relpath(build, ROOT)} {shown}",
            "cwd": os.path.relpath(cwd, ROOT), "rc": rc, "wall_s": wall, "tail": tail}


def log_stats(path):
    """Sum of the loop times and steps of all runs in a LAMMPS log, the atom count, errors."""
    text = Path(path).read_text(errors="replace") if Path(path).exists() else ""
    loops = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    err = re.findall(r"^(ERROR.*|WARNING.*)$", text, re.M)
    w = re.findall(r"Total wall time: (\d+):(\d+):(\d+)", text)
    wall = (int(w[-1][0]) * 3600 + int(w[-1][1]) * 60 + int(w[-1][2])) if w else None
    return {"loop_s": sum(float(l[0]) for l in loops), "steps": sum(int(l[2]) for l in loops),
            "wall_s": wall,
            "atoms": int(loops[-1][3]) if loops else None, "runs": len(loops),
            "messages": sorted(set(err))[:10]}


def read_hist(path):
    rows = []
    for l in Path(path).read_text().splitlines():
        if l.startswith("#") or not l.strip():
            continue
        try:
            rows.append([float(x) for x in l.split()])
        except ValueError:
            continue
    a = np.array(rows)
    return {c: a[:, i] for i, c in enumerate(COLS)}


def read_final(path):
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    d = np.array([[float(v) for v in l.split()] for l in lines[start + 1:] if l.strip()])
    d = d[np.argsort(d[:, 0])]
    return {"id": d[:, 0], "x": d[:, 1], "y": d[:, 2], "z": d[:, 3], "epsp": d[:, 4]}


# ---------------------------------------------------------------- upsetting

def analytic_force(h, h0, A0):
    """Frictionless homogeneous upsetting, rigid-plastic: F = sigma_y(eps) A0 h0/h,
    eps = ln(h0/h), sigma_y = 0.5 + 0.002 eps GPa."""
    eps = np.log(h0 / h)
    return (SIGY + HARD * eps) * A0 * h0 / h


def widths(fin, l0):
    """Centre-to-centre widths (mean of x and y) of the layer at mid-height and of the
    top and bottom particle layers (barrelling: mid wider than ends)."""
    def w(sel):
        return 0.5 * (np.ptp(fin["x"][sel]) + np.ptp(fin["y"][sel]))
    z = fin["z"]
    zmid = 0.5 * (z.min() + z.max())
    mid = w(np.abs(z - zmid) <= 0.5 * l0 + 1e-9)
    top = w(z >= z.max() - 0.5 * l0)
    bot = w(z <= z.min() + 0.5 * l0)
    return mid, top, bot


UPSET_RUNS = [("tlsph", "dies"), ("machdyn", "dies"), ("tlsph", "layers"), ("machdyn", "layers")]
LABEL = {("tlsph", "dies"): "plugin, STL dies", ("machdyn", "dies"): "MACHDYN, STL dies",
         ("tlsph", "layers"): "plugin, driven end layers",
         ("machdyn", "layers"): "MACHDYN, driven end layers"}


def upset(a):
    l0, LX, H = a.l0, 10.0, 12.0
    case = "upset" if l0 == 1.0 else f"upset-l0-{l0:g}"
    out = OUT / case
    out.mkdir(parents=True, exist_ok=True)
    todo = [r for r in UPSET_RUNS if not a.only or f"{r[0]}-{r[1]}" in a.only.split(",")]
    variables = dict(l0=l0, LX=LX, H=H, stroke=a.stroke, vmax=20.0, ramp=0.5, nseg=10,
                     q1=0.6, q2=0.0, hg=10.0, Ec=80.0, hp=1.0, dies=str(out / "dies"))
    res = {"case": case, "variables": variables,
           "dies": upset_dies(out / "dies", H)}
    runs = {}
    if not a.analyse_only:
        for code, drive in todo:
            tag = f"{code}-{drive}"
            print(f"upset: running {tag} ...", flush=True)
            runs[tag] = lmp_run(HERE / "upset" / f"in.upset.{code}", out,
                                dict(variables, drive=drive, tag=tag), f"log.{tag}.lammps",
                                a.timeout)
            print(f"  rc {runs[tag]['rc']} wall {runs[tag]['wall_s']:.1f} s", flush=True)
            (out / "runs.json").write_text(json.dumps(runs, indent=2) + "\n")
    else:
        f = out / "runs.json"
        runs = json.loads(f.read_text()) if f.exists() else {}
    res["runs"] = runs
    A0, h0 = LX * LX, H
    hist = {}
    res["runs_done"] = [f"{c}-{d}" for c, d in todo]
    for code, drive in todo:
        tag = f"{code}-{drive}"
        hist[tag] = h = read_hist(out / f"force.{tag}.dat")
        fin = read_final(out / f"final.{tag}.dump")
        st = log_stats(out / f"log.{tag}.lammps")
        if tag not in runs:     # run by hand or by an interrupted driver: wall time of the log
            runs[tag] = {"wall_s": st["wall_s"], "command": "see the log", "rc": None}
        s, Fd, Fs = h["stroke"], h["F_die"], h["F_stress"]
        Fa = analytic_force(h0 - s, h0, A0)
        sel = s >= 0.5          # flow regime: after the ramp (elastic rise, ringing)
        mid, top, bot = widths(fin, l0)
        n = len(fin["id"])
        res[tag] = {
            "code": code, "drive": drive, "particles": n, "steps": st["steps"],
            "loop_s": st["loop_s"], "wall_s": runs[tag]["wall_s"], "runs": st["runs"],
            "messages": st["messages"],
            "particle_steps_per_s": n * st["steps"] / st["loop_s"] if st["loop_s"] else None,
            "final_stroke_mm": float(s[-1]),
            "final_F_die_kN": float(Fd[-1]), "final_F_stress_kN": float(Fs[-1]),
            "final_F_die_lower_kN": float(h["F_die_lower"][-1]),
            "final_F_analytic_kN": float(Fa[-1]), "peak_F_die_kN": float(Fd.max()),
            "F_die_err_final": float(Fd[-1] / Fa[-1] - 1),
            "F_stress_err_final": float(Fs[-1] / Fa[-1] - 1),
            "F_die_err_mean": float(np.mean(Fd[sel] / Fa[sel] - 1)),
            "F_stress_err_mean": float(np.mean(Fs[sel] / Fa[sel] - 1)),
            "max_plastic_strain": float(fin["epsp"].max()),
            "mean_plastic_strain": float(fin["epsp"].mean()),
            "min_detF": float(h["Jmin"].min()) if code == "tlsph" else None,
            "max_detF": float(h["Jmax"].max()) if code == "tlsph" else None,
            "width_mid_mm": mid, "width_top_mm": top, "width_bottom_mm": bot,
            "barrel_mm": mid - 0.5 * (top + bot),
            "billet_height_mm": float(np.ptp(fin["z"]) + l0)}
    hf = h0 - res[res["runs_done"][0]]["final_stroke_mm"]
    res["ideal"] = {"final_height_mm": hf, "plastic_strain": float(np.log(h0 / hf)),
                    "width_mm": float((LX - l0) * np.sqrt(h0 / hf)),
                    "final_F_kN": float(analytic_force(hf, h0, A0))}
    if "tlsph-layers" in res and "machdyn-layers" in res:
      t, m = res["tlsph-layers"], res["machdyn-layers"]
      res["layers_plugin_vs_machdyn"] = {
        "final_F_die": t["final_F_die_kN"] / m["final_F_die_kN"] - 1,
        "max_plastic_strain": t["max_plastic_strain"] / m["max_plastic_strain"] - 1,
        "width_mid": t["width_mid_mm"] / m["width_mid_mm"] - 1,
        "barrel": t["barrel_mm"] / m["barrel_mm"] - 1}
    png = IMG / "machdyn-upset-force.png" if case == "upset" else out / "force.png"
    res["plot"] = os.path.relpath(png, ROOT)
    plot_upset(hist, h0, A0, png, l0)
    (out / "compare.json").write_text(json.dumps(res, indent=2) + "\n")
    md = upset_md(res)
    (out / "compare.md").write_text(md)
    print(md)
    if not a.no_doc:
        put_doc("UPSET" if case == "upset" else "UPSET-L0-" + f"{l0:g}", md,
                " ".join(["upset"] + ([f"--l0 {l0:g}"] if l0 != 1.0 else [])
                         + ([f"--only {a.only}"] if a.only else [])))
    return res



def save_plot(fig, png):
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    import matplotlib.pyplot as plt
    plt.close(fig)


def plot_upset(hist, h0, A0, png, l0=1.0):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    smax = max(h["stroke"].max() for h in hist.values())
    s = np.linspace(0.0, smax, 200)[1:]
    ax.plot(s, analytic_force(h0 - s, h0, A0), "k-", lw=1.2,
            label=r"analytic, frictionless: $\sigma_y(\varepsilon) A_0 h_0/h$")
    sty = {"tlsph-dies": dict(color="C0", lw=2.0), "machdyn-dies": dict(color="C3", lw=2.0),
           "tlsph-layers": dict(color="C0", lw=1.2, ls="--"),
           "machdyn-layers": dict(color="C3", lw=1.2, ls="--")}
    for tag in hist:
        code, drive = tag.split("-")
        what = "upper-die reaction" if drive == "dies" else "top-layer reaction"
        if code == "machdyn" and drive == "dies":
            what = "force on upper-die triangles"
        ax.plot(hist[tag]["stroke"], hist[tag]["F_die"], **sty[tag],
                label=f"{LABEL[(code, drive)]}: {what}")
    ax.set_xlabel("upper die travel [mm]  (h0 = 12 mm)")
    ax.set_ylabel("press force [kN]")
    ax.set_title(f"frictionless upsetting, steel block 10 x 10 x 12 mm, l0 {l0:g} mm, 20 m/s")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="center right", fontsize=8)
    save_plot(fig, png)


def upset_md(res):
    R = [res[t] for t in res["runs_done"]]
    ideal = res["ideal"]
    pct = lambda x: f"{100 * x:+.1f} %"
    na = lambda x, f: "n/a" if x is None else f.format(x)

    def row(label, fn, ideal_val=""):
        return f"| {label} | " + " | ".join(fn(r) for r in R) + f" | {ideal_val} |"
    out = ["| quantity | " + " | ".join(LABEL[(r['code'], r['drive'])] for r in R)
           + " | analytic / ideal |", "|---|" + "---:|" * (len(R) + 1)]
    out += [
        row("particles", lambda r: f"{r['particles']}"),
        row("final die travel [mm]", lambda r: f"{r['final_stroke_mm']:.3f}",
            f"{12 - ideal['final_height_mm']:.3f} ({100 * (12 - ideal['final_height_mm']) / 12:.1f} %)"),
        row("final press force [kN] (die / top-layer reaction)", lambda r: f"{r['final_F_die_kN']:.1f}",
            f"{ideal['final_F_kN']:.1f}"),
        row("final lower-die / bottom-layer reaction [kN]", lambda r: f"{r['final_F_die_lower_kN']:.1f}",
            f"{ideal['final_F_kN']:.1f}"),
        row("error of the final press force vs analytic", lambda r: pct(r["F_die_err_final"])),
        row("mean error of the press force, travel >= 0.5 mm", lambda r: pct(r["F_die_err_mean"])),
        row("final -sum sigma_zz V0 / h [kN]", lambda r: f"{r['final_F_stress_kN']:.1f}",
            f"{ideal['final_F_kN']:.1f}"),
        row("max plastic strain", lambda r: f"{r['max_plastic_strain']:.4f}",
            f"{ideal['plastic_strain']:.4f} (uniform)"),
        row("mean plastic strain", lambda r: f"{r['mean_plastic_strain']:.4f}",
            f"{ideal['plastic_strain']:.4f}"),
        row("billet height at the end [mm]", lambda r: f"{r['billet_height_mm']:.3f}",
            f"{ideal['final_height_mm']:.3f}"),
        row("width at mid-height [mm] (centre to centre)", lambda r: f"{r['width_mid_mm']:.3f}",
            f"{ideal['width_mm']:.3f}"),
        row("width of top / bottom layer [mm]",
            lambda r: f"{r['width_top_mm']:.3f} / {r['width_bottom_mm']:.3f}", f"{ideal['width_mm']:.3f}"),
        row("barrelling: mid minus mean end width [mm]", lambda r: f"{r['barrel_mm']:+.3f}", "0"),
        row("min / max det F over the run",
            lambda r: "n/a" if r["min_detF"] is None else f"{r['min_detF']:.4f} / {r['max_detF']:.4f}"),
        row("time steps", lambda r: f"{r['steps']}"),
        row("loop time [s] (1 rank)", lambda r: f"{r['loop_s']:.2f}"),
        row("wall time of the run [s]", lambda r: f"{r['wall_s']:.2f}"),
        row("particle-steps per second (loop time)",
            lambda r: f"{r['particle_steps_per_s'] / 1e6:.3f} M"),
    ]
    md = "\n".join(out) + "\n"
    lv = res.get("layers_plugin_vs_machdyn")
    if lv:
      md += (f"\nDriven end layers, plugin relative to MACHDYN: final force {pct(lv['final_F_die'])}, "
           f"max plastic strain {pct(lv['max_plastic_strain'])}, mid-height width "
           f"{pct(lv['width_mid'])}, barrelling {pct(lv['barrel'])}.\n")
    return md


# ---------------------------------------------------------------- pipe

def read_plugin_pipe():
    d = ROOT / "build" / "forging" / "pipe-quick"
    res = {"dir": os.path.relpath(d, ROOT)}
    rows = []
    if (d / "force_stroke.csv").exists() and (d / "summary.json").exists():
        import csv
        rows = list(csv.DictReader((d / "force_stroke.csv").open()))
    complete = bool(rows) and float(rows[-1]["stroke_mm"]) >= 11.0 - 1e-3
    if complete:
        res["stroke"] = np.array([float(r["stroke_mm"]) for r in rows])
        res["force"] = np.array([float(r["force_kN"]) for r in rows])
        text = (d / "log.lammps").read_text(errors="replace") if (d / "log.lammps").exists() else ""
        loops = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
        res["summary"] = {"particles": int(loops[-1][3]) if loops else None,
                          "steps": sum(int(l[2]) for l in loops), "stroke_mm": float(rows[-1]["stroke_mm"]),
                          "peak_force_kN": float(res["force"].max()),
                          "final_force_kN": float(res["force"][-1]),
                          "resets": int(float(rows[-1]["resets"])),
                          "max_plastic_strain": max(float(r["max_plastic_strain"]) for r in rows),
                          "loop_s": sum(float(l[0]) for l in loops),
                          "ranks": int(loops[0][1]) if loops else None,
                          "csv_mtime": time.strftime("%Y-%m-%d %H:%M", time.localtime(
                              (d / "force_stroke.csv").stat().st_mtime))}
        res["source"] = "force_stroke.csv and log.lammps"
    else:   # doc/forging.md "Quick-run results"
        res["summary"] = {"particles": 8512, "steps": 38637, "peak_force_kN": 544.0,
                          "loop_s": 696.0, "ranks": 2, "stroke_mm": 11.0}
        res["source"] = "doc/forging.md table"
    return res


def pipe(a):
    case = "pipe" if a.punch == "stl" else "pipe-ppunch"
    out = OUT / case
    out.mkdir(parents=True, exist_ok=True)
    l0 = 0.8
    dies = pipe_dies(OUT / "pipe" / "dies", l0, a.max_edge)
    v = dies["vars"]
    variables = dict(l0=l0, RC=v["RC"], RB=v["RB"], HB=v["HB"], gap=v["gap"], stroke=a.stroke,
                     vmax=v["vmax"], ramp=v["ramp"], nseg=10, cpulimit=a.cpu_limit,
                     dies=str(OUT / "pipe" / "dies"))
    res = {"case": case, "punch": a.punch, "variables": variables, "dies": dies}
    infile = "in.pipe.machdyn" if a.punch == "stl" else "in.pipe.ppunch.machdyn"
    if not a.analyse_only:
        print(f"{case}: running machdyn ...", flush=True)
        run = lmp_run(HERE / "pipe" / infile, out, variables, "log.machdyn.lammps",
                      a.timeout)
        print(f"  rc {run['rc']} wall {run['wall_s']:.1f} s", flush=True)
        (out / "run.json").write_text(json.dumps(run, indent=2) + "\n")
    else:
        run = json.loads((out / "run.json").read_text())
    res["run"] = run
    st = log_stats(out / "log.machdyn.lammps")
    text = (out / "log.machdyn.lammps").read_text(errors="replace")
    h = read_pipe_hist(out / "force.machdyn.dat")
    n = st["atoms"]
    billet = int(re.search(r"Created (\d+) atoms", text).group(1))
    m = {"particles": billet, "atoms_with_triangles": n, "steps": st["steps"],
         "loop_s": st["loop_s"], "wall_s": run["wall_s"], "rc": run["rc"],
         "messages": st["messages"],
         "particle_steps_per_s": billet * st["steps"] / st["loop_s"] if st["loop_s"] else None,
         "last_stroke_mm": float(h["stroke"][-1]), "peak_F_stress_kN": float(np.nanmax(h["F_stress"])),
         "peak_F_punch_kN": float(np.nanmax(h["F_die"])),
         "peak_F_container_z_kN": float(np.nanmax(h["F_die_lower"])),
         "max_plastic_strain": float(np.nanmax(h["epsmax"])),
         "max_speed": float(np.nanmax(h["spdmax"])),
         "deleted_final": int(h["deleted"][-1]),
         "max_inside_punch": int(np.nanmax(h["inpunch"])),
         "max_outside_container": int(np.nanmax(h["outcont"])),
         "stopped_by": ("stroke" if re.search(r"^MACHDYN PIPE DONE", text, re.M) else
                        "CPU-time limit" if re.search(r"^MACHDYN PIPE CPU LIMIT", text, re.M) else
                        "error: " + "; ".join(l for l in st["messages"] if l.startswith("ERROR"))
                        or f"rc {run['rc']}")}
    # first stroke at which something degrades
    def first(mask):
        i = np.flatnonzero(mask)
        return float(h["stroke"][i[0]]) if len(i) else None
    m["first_stroke_particle_inside_punch"] = first(h["inpunch"] > 0)
    m["first_stroke_particle_deleted"] = first(h["deleted"] > 0)
    m["stroke_10pct_deleted"] = first(h["deleted"] > 0.1 * billet)
    m["first_stroke_nonfinite"] = first(~np.isfinite(h["F_stress"]))
    res["machdyn"] = m
    p = read_plugin_pipe()
    res["plugin"] = {"source": p["source"], "dir": p["dir"], **p["summary"]}
    if "stroke" in p:
        s_m = h["stroke"]
        # plugin force at MACHDYN's strokes (for the ratio table)
        marks = [x for x in (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 11.0) if x <= s_m[-1] + 1e-9]
        tab = []
        for x in marks:
            i = int(np.argmin(np.abs(s_m - x)))
            j = int(np.argmin(np.abs(p["stroke"] - x)))
            tab.append({"stroke_mm": x, "machdyn_F_stress_kN": float(h["F_stress"][i]),
                        "machdyn_F_punch_kN": float(h["F_die"][i]),
                        "plugin_F_kN": float(p["force"][j]), "machdyn_epsmax": float(h["epsmax"][i]),
                        "machdyn_deleted": int(h["deleted"][i]),
                        "machdyn_inside_punch": int(h["inpunch"][i])})
        res["table"] = tab
        res["plugin"]["peak_force_within_machdyn_stroke_kN"] = float(
            p["force"][p["stroke"] <= s_m[-1] + 1e-9].max())
    res["plot"] = os.path.relpath(IMG / "machdyn-pipe-force.png", ROOT)
    hs = {}
    for c in ("pipe", "pipe-ppunch"):
        if (OUT / c / "force.machdyn.dat").exists():
            hs[c] = h if c == case else read_pipe_hist(OUT / c / "force.machdyn.dat")
    plot_pipe(hs, p, IMG / "machdyn-pipe-force.png")
    (out / "compare.json").write_text(json.dumps(res, indent=2) + "\n")
    md = pipe_md(res)
    (out / "compare.md").write_text(md)
    print(md)
    if not a.no_doc:
        put_doc(case.upper(), md, "pipe" + (" --punch particles" if a.punch != "stl" else "")
                + f" --cpu-limit {a.cpu_limit:g}")
    return res


PIPE_COLS = ["step", "time", "stroke", "F_die", "F_die_lower", "F_stress", "epsmax", "spdmax",
             "vmmax", "inpunch", "outcont", "deleted", "ke"]


def read_pipe_hist(path):
    rows = []
    for l in Path(path).read_text().splitlines():
        if l.startswith("#") or not l.strip():
            continue
        vals = []
        for x in l.split():
            try:
                vals.append(float(x))
            except ValueError:
                vals.append(float("nan"))
        if len(vals) == len(PIPE_COLS):
            rows.append(vals)
    a = np.array(rows)
    return {c: a[:, i] for i, c in enumerate(PIPE_COLS)}


def plot_pipe(hs, p, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.2, 4.8))
    if "stroke" in p:
        ax.plot(p["stroke"], p["force"], color="C0", lw=1.5,
                label="plugin (friction 0.1, resets up 0.5): punch reaction")
    for key, color, punch, pair, force in (
            ("pipe-ppunch", "C3", "particle punch", "smd/hertz", "punch reaction"),
            ("pipe", "C1", "STL punch", "smd/tri_surface", "force on punch triangles")):
        if key not in hs:
            continue
        h = hs[key]
        ax.plot(h["stroke"], h["F_die"], color=color, lw=1.5,
                label=f"MACHDYN, {punch} ({pair}): {force}")
        ax.plot(h["stroke"], h["F_stress"], color=color, lw=0.8, ls=":",
                label=rf"MACHDYN, {punch}: $-\sum \sigma_{{zz}} V_0 / z_{{nose}}$")
    ax.set_xlabel("punch stroke [mm]")
    ax.set_ylabel("punch force [kN]")
    ax.set_title("seamless pipe (quick, l0 0.8 mm): plugin vs MACHDYN, no reference update in MACHDYN",
                 fontsize=9)
    ax.set_xlim(0, 11.2)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=7.5)
    save_plot(fig, png)


def pipe_md(res):
    m, p = res["machdyn"], res["plugin"]
    fmt = lambda x, f="{:.1f}": "n/a" if x is None else f.format(x)
    out = ["| quantity | plugin (reference run) | MACHDYN |", "|---|---:|---:|",
           f"| particles | {p.get('particles')} | {m['particles']} (+ {m['atoms_with_triangles'] - m['particles']} {'die triangles' if res['punch'] == 'stl' else 'container triangles and punch particles'}) |",
           f"| stroke reached [mm] | {fmt(p.get('stroke_mm'), '{:.2f}')} | {m['last_stroke_mm']:.2f} (stopped by {m['stopped_by']}) |",
           f"| peak punch force [kN] | {fmt(p.get('peak_force_kN'))} | {m['peak_F_stress_kN']:.1f} (stress sum), {m['peak_F_punch_kN']:.1f} ({'triangles' if res['punch'] == 'stl' else 'punch reaction'}) |"]
    if "peak_force_within_machdyn_stroke_kN" in p:
        out.append(f"| peak punch force up to MACHDYN's last stroke [kN] | "
                   f"{p['peak_force_within_machdyn_stroke_kN']:.1f} | {m['peak_F_stress_kN']:.1f} |")
    out += [f"| max plastic strain | {fmt(p.get('max_plastic_strain'), '{:.3f}')} (full stroke) | {m['max_plastic_strain']:.3f} |",
            f"| first stroke with a particle deleted (det F outside 0.2-2) [mm] | | {fmt(m['first_stroke_particle_deleted'], '{:.2f}')} |",
            f"| particles deleted by the last stroke | 0 (lost: {p.get('lost_particles', 'n/a')}) | {m['deleted_final']} ({100 * m['deleted_final'] / m['particles']:.1f} %) |",
            f"| max particle speed [m/s] | | {m['max_speed']:.1f} |",
            f"| first stroke with a particle inside the punch [mm] | | {fmt(m['first_stroke_particle_inside_punch'], '{:.2f}')} (max {m['max_inside_punch']} at once) |",
            f"| particles outside the container wall (max at once) | | {m['max_outside_container']} |",
            f"| reference resets | {p.get('resets', 'n/a')} | none (not available) |",
            f"| time steps | {p.get('steps')} | {m['steps']} |",
            f"| loop time [s] | {fmt(p.get('loop_s'))} ({p.get('ranks')} ranks) | {m['loop_s']:.1f} (1 rank) |",
            f"| particle-steps per second per rank | "
            f"{fmt(p['particles'] * p['steps'] / p['loop_s'] / p['ranks'] / 1e6 if p.get('loop_s') else None, '{:.3f} M')} | "
            f"{m['particle_steps_per_s'] / 1e6:.3f} M |"]
    md = "\n".join(out) + "\n"
    if res.get("table"):
        md += ("\n| stroke [mm] | plugin force [kN] | MACHDYN stress-sum force [kN] | MACHDYN "
               "punch force (STL: on the triangles; particles: reaction) [kN] | MACHDYN max eps_p | MACHDYN particles deleted | MACHDYN "
               "particles inside punch |\n|---:|---:|---:|---:|---:|---:|---:|\n")
        for r in res["table"]:
            md += (f"| {r['stroke_mm']:.1f} | {r['plugin_F_kN']:.1f} | {r['machdyn_F_stress_kN']:.1f} | "
                   f"{r['machdyn_F_punch_kN']:.1f} | {r['machdyn_epsmax']:.3f} | "
                   f"{r['machdyn_deleted']} | {r['machdyn_inside_punch']} |\n")
    return md


# ---------------------------------------------------------------- doc

def put_doc(tag, md, cmd=None):
    """Replace the text between <!-- BEGIN tag --> and <!-- END tag --> in the doc page."""
    if not DOC.exists():
        print(f"{DOC} missing: tables not written into it")
        return
    text = DOC.read_text()
    b, e = f"<!-- BEGIN {tag} -->", f"<!-- END {tag} -->"
    if b not in text or e not in text:
        print(f"markers {b} / {e} missing in {DOC}")
        return
    pre, rest = text.split(b, 1)
    _, post = rest.split(e, 1)
    gen = f"Generated by `examples/machdyn-compare/forging_compare.py {cmd or tag.lower()}`:\n\n"
    DOC.write_text(pre + b + "\n" + gen + md + e + post)
    print(f"updated {DOC} ({tag})")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", choices=["upset", "pipe", "doc"])
    ap.add_argument("--l0", type=float, default=1.0, help="upset: particle spacing [mm]")
    ap.add_argument("--stroke", type=float, default=None,
                    help="die travel [mm] (upset 3.0 = 25 %%, pipe 11.0)")
    ap.add_argument("--cpu-limit", type=float, default=780.0,
                    help="pipe: stop MACHDYN after this CPU time [s]")
    ap.add_argument("--max-edge", type=float, default=1.0,
                    help="pipe: longest triangle edge of MACHDYN's die meshes [mm]")
    ap.add_argument("--punch", default="stl", choices=["stl", "particles"],
                    help="pipe: MACHDYN punch as the STL die (as asked) or as a driven particle body")
    ap.add_argument("--only", default="", help="upset: comma list of runs, e.g. tlsph-dies,machdyn-layers")
    ap.add_argument("--timeout", type=float, default=1500.0, help="per LAMMPS run [s]")
    ap.add_argument("--analyse-only", action="store_true", help="reuse the runs in build/")
    ap.add_argument("--no-doc", action="store_true", help="do not touch doc/machdyn-forging.md")
    a = ap.parse_args(argv)
    if a.case == "doc":
        cmds = {"upset": "upset", "upset-l0-0.5": "upset --l0 0.5 --only tlsph-dies",
                "pipe": "pipe --cpu-limit 420", "pipe-ppunch": "pipe --punch particles --cpu-limit 840"}
        for tag, cmd in cmds.items():
            f = OUT / tag / "compare.md"
            if f.exists():
                put_doc(tag.upper(), f.read_text(), cmd)
        return 0
    if a.stroke is None:
        a.stroke = 3.0 if a.case == "upset" else 11.0
    (upset if a.case == "upset" else pipe)(a)
    return 0


if __name__ == "__main__":
    sys.exit(main())
