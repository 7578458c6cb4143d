#!/usr/bin/env python3
"""LAMMPS's own MACHDYN examples aluminum_strip_pull and rubber_strip_pull, side by side.

Each example's original input (examples/PACKAGES/machdyn/NAME/in.NAME of the LAMMPS source
tree; pair smd/tlsph) and its translation by tools/machdyn2tlsph (pair tlsph; with
--drop-output where the input has output computes without an equivalent) run in the same
LAMMPS binary through tools/lmp. Both inputs print their stress-strain curve with
`fix stress_curve all print 10 "... ${strain} ${stress}" file stress_strain.dat`
(engineering strain of the distance between the centres of mass of the two end groups,
stress = the mean of the two end reactions / the 20 mm initial width); the last two columns
are strain and stress in both.

    compare.py [--host pypi] [--examples aluminum_strip_pull rubber_strip_pull]
               [--steps NAME=N ...] [--no-variants] [--out DIR] [--png-dir DIR]

Per example and configuration, the run's last `run N` is replaced by `run STEPS` (default:
the example's own length, 2000 and 2500 steps, a few seconds each) and `undump dump_id` is
inserted before it (the dumps are output only). Configurations:

* `original`: the example as it is;
* `q0` (q1 = q2 = 0), `hg0` (hg = 0): one of the two switched off;
* `q0hg0`: both inputs with q1 = q2 = hg = 0 (the `variable q1/q2/hg equal ...` lines of the
  MACHDYN input replaced before translation): no artificial viscosity, no hourglass control,
  the two terms the codes define differently;
* `q0hg0_fixeddt`: as q0hg0, and MACHDYN's `fix smd/adjust_dt` replaced by the plugin's
  fixed step (the translation's `timestep` value), so both take the same steps.

The curves are compared at equal strain (linear interpolation of each code's curve): the
stress at a few strains, the relative difference there, the RMS difference over the common
strain range relative to the largest stress, and the initial slope. Writes OUT/compare.json
(numbers and commands), the runs under OUT/NAME/CONFIG/{machdyn,tlsph}/ and one plot per
example, PNG_DIR/NAME.png. The functions are also used by
unittest/python/test_machdyn_examples.py.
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
TOOL = ROOT / "tools" / "machdyn2tlsph"
CODES = ("machdyn", "tlsph")
EXAMPLES = ("aluminum_strip_pull", "rubber_strip_pull")
# strains at which the stress is reported (aluminum: yield at about 0.45 %)
STRAINS = {
    "aluminum_strip_pull": [0.001, 0.002, 0.003, 0.004, 0.005, 0.006, 0.008, 0.010, 0.012],
    "rubber_strip_pull": [0.01, 0.02, 0.05, 0.08, 0.10, 0.12, 0.15],
}
# strain range of the initial slope
SLOPE = {"aluminum_strip_pull": (0.0005, 0.003), "rubber_strip_pull": (0.005, 0.03)}
CONFIGS = ("original", "q0", "hg0", "q0hg0", "q0hg0_fixeddt")
ZEROED = {"original": (), "q0": ("q1", "q2"), "hg0": ("hg",), "q0hg0": ("q1", "q2", "hg"),
          "q0hg0_fixeddt": ("q1", "q2", "hg")}


def debian_src():
    """The unpacked Debian LAMMPS source tree (tools/setup-hosts.sh writes its path)."""
    if os.environ.get("DEBIAN_SRC"):
        return Path(os.environ["DEBIAN_SRC"])
    cache = Path(os.environ.get("TLSPH_CACHE", Path.home() / ".cache" / "tlsph"))
    env = cache / "hosts-source.env"
    if env.is_file():
        for line in env.read_text().splitlines():
            if line.startswith("DEBIAN_SRC="):
                return Path(line.split("=", 1)[1].strip())
    return cache / "debian-src" / "lammps-4Feb2025"


def example_input(name):
    return debian_src() / "examples" / "PACKAGES" / "machdyn" / name / f"in.{name}"


# ---------------------------------------------------------------- inputs

def set_variable(src, name, value):
    """Replace the value of `variable NAME equal ...` (the example's own definition)."""
    new, n = re.subn(rf"^(variable\s+{name}\s+equal\s+)\S+", rf"\g<1>{value}", src,
                     count=1, flags=re.M)
    assert n == 1, f"no 'variable {name} equal' in the input"
    return new


def set_run(src, steps):
    """Replace the last `run N` by `run STEPS`, with the dump switched off before it."""
    runs = list(re.finditer(r"^run\s+\d+.*$", src, flags=re.M))
    assert runs, "no run command"
    m = runs[-1]
    return src[:m.start()] + f"undump          dump_id\nrun             {steps}" + src[m.end():]


def translate(src, workdir):
    """tools/machdyn2tlsph on src; --drop-output only if it is needed. Returns (text, args)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.machdyn.orig").write_text(src)
    for args in ([], ["--drop-output"]):
        out = workdir / "in.tlsph.translated"
        p = subprocess.run([sys.executable, str(TOOL), str(workdir / "in.machdyn.orig"),
                            "-o", str(out), *args], capture_output=True, text=True, timeout=60)
        if p.returncode == 0:
            return out.read_text(), args, p.stderr
    raise RuntimeError(f"machdyn2tlsph failed with --drop-output too:\n{p.stderr}")


def fixed_step_machdyn(src, dt_expr):
    """MACHDYN input with smd/adjust_dt replaced by a fixed step (f_dtfix -> time)."""
    new, n = re.subn(r"^fix\s+dtfix\s+\S+\s+smd/adjust_dt.*$", f"timestep        {dt_expr}",
                     src, flags=re.M)
    assert n == 1
    return new.replace("f_dtfix", "time")


def inputs(name, config, steps=None):
    """(MACHDYN input, plugin input, translation info) of one example and configuration."""
    src = example_input(name).read_text()
    for v in ZEROED[config]:
        src = set_variable(src, v, "0.0")
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        tl, args, warnings = translate(src, tmp)
    if config == "q0hg0_fixeddt":
        dt = re.search(r"^timestep\s+(.*)$", tl, flags=re.M).group(1)
        src = fixed_step_machdyn(src, dt)
    if steps is None:
        steps = int(re.findall(r"^run\s+(\d+)", src, flags=re.M)[-1])
    return set_run(src, steps), set_run(tl, steps), {"tool_args": args, "steps": steps,
                                                     "tool_warnings": warnings.strip()}


# ---------------------------------------------------------------- running

def run_lammps(script, workdir, host="pypi", build=None, timeout=600):
    """Run script in workdir with tools/lmp; return wall and loop time and the command."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.lmp").write_text(script)
    cmd = [str(ROOT / "tools" / "lmp"), "--host", host, "-np", "1", "-in", "in.lmp",
           "-log", "log.lammps", "-screen", "none"]
    env = dict(os.environ)
    if build:
        env["TLSPH_BUILD_DIR"] = str(build)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True,
                       timeout=timeout)
    wall = time.perf_counter() - t0
    log = workdir / "log.lammps"
    text = log.read_text() if log.exists() else ""
    if p.returncode != 0 or "\nERROR" in text:
        raise RuntimeError(f"LAMMPS failed in {workdir} (rc {p.returncode}):\n"
                           + (p.stdout + p.stderr + text)[-3000:])
    m = re.search(r"Loop time of (\S+) on \d+ procs for (\d+) steps", text)
    return {"command": " ".join(cmd), "cwd": str(workdir), "wall_s": round(wall, 3),
            "loop_s": float(m.group(1)) if m else None,
            "steps": int(m.group(2)) if m else None}


def read_curve(path):
    """(strain, stress) of a stress_strain.dat: its last two columns."""
    rows = [[float(v) for v in l.split()] for l in Path(path).read_text().splitlines()
            if l.strip() and not l.startswith("#")]
    a = np.array(rows)
    return a[:, -2], a[:, -1]


def read_dt(log):
    """Time steps of the thermo output (column Dt) of a log."""
    lines = Path(log).read_text().splitlines()
    i = max(k for k, l in enumerate(lines) if l.split()[:2] == ["Step", "Dt"])
    dts = []
    for l in lines[i + 1:]:
        p = l.split()
        if len(p) < 2 or not p[0].isdigit():
            break
        dts.append(float(p[1]))
    return np.array(dts[1:])   # step 0 of a smd/adjust_dt run shows the 1e-16 start value


# ---------------------------------------------------------------- analysis

def compare_curves(name, curves, strains=None):
    """Differences between the MACHDYN and plugin curves {code: (strain, stress)}."""
    (em, sm), (et, st) = curves["machdyn"], curves["tlsph"]
    top = min(em.max(), et.max())
    lo = 0.1 * top
    grid = np.linspace(lo, top, 200)
    Sm = np.interp(grid, em, sm)
    St = np.interp(grid, et, st)
    smax = max(np.abs(Sm).max(), np.abs(St).max())
    res = {"final_strain": {"machdyn": float(em[-1]), "tlsph": float(et[-1])},
           "final_stress_GPa": {"machdyn": float(sm[-1]), "tlsph": float(st[-1])},
           "common_strain_range": [float(lo), float(top)],
           "rms_diff_rel_max_stress": float(np.sqrt(np.mean((St - Sm) ** 2)) / smax),
           "max_diff_rel_max_stress": float(np.abs(St - Sm).max() / smax),
           "at_strain": []}
    for e in (strains if strains is not None else STRAINS[name]):
        if e > top:
            continue
        a, b = float(np.interp(e, em, sm)), float(np.interp(e, et, st))
        res["at_strain"].append({"strain": e, "machdyn_GPa": a, "tlsph_GPa": b,
                                 "rel_diff": (b - a) / a})
    e0, e1 = SLOPE[name]
    if top > e1:
        res["slope_GPa"] = {}
        for code, (e, s) in curves.items():
            m = (e >= e0) & (e <= e1)
            res["slope_GPa"][code] = float(np.polyfit(e[m], s[m], 1)[0])
        res["slope_rel_diff"] = res["slope_GPa"]["tlsph"] / res["slope_GPa"]["machdyn"] - 1
    return res


def run_example(name, config, outdir, host="pypi", build=None, steps=None):
    """Both codes on one example and configuration; the comparison and the curves."""
    md, tl, info = inputs(name, config, steps)
    outdir = Path(outdir)
    res = {"config": config, **info, "runs": {}, "time_step": {}}
    curves = {}
    for code, script in (("machdyn", md), ("tlsph", tl)):
        d = outdir / code
        res["runs"][code] = run_lammps(script, d, host=host, build=build)
        curves[code] = read_curve(d / "stress_strain.dat")
        dt = read_dt(d / "log.lammps")
        res["time_step"][code] = {"min": float(dt.min()), "max": float(dt.max()),
                                  "mean": float(dt.mean())}
    res.update(compare_curves(name, curves))
    return res, curves


# ---------------------------------------------------------------- plotting

def plot(name, results, curves, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 7.5), sharex=True,
                                 gridspec_kw={"height_ratios": [2.2, 1]})
    e, s = curves["original"]["machdyn"]
    ax.plot(e, s, "-", color="C0", lw=2.2, label="MACHDYN (pair smd/tlsph), original input")
    e, s = curves["original"]["tlsph"]
    ax.plot(e, s, "--", color="C3", lw=1.6, label="plugin (pair tlsph), machdyn2tlsph translation")
    if "q0hg0" in curves:
        for code, st, c in (("machdyn", "-", "C0"), ("tlsph", "--", "C3")):
            e, s = curves["q0hg0"][code]
            ax.plot(e, s, st, color=c, lw=0.9, alpha=0.6,
                    label=f"{'MACHDYN' if code == 'machdyn' else 'plugin'}, q1 = hg = 0")
    if name == "rubber_strip_pull":
        x = np.linspace(0, 0.1, 2)
        ax.plot(x, 1.1 * x, ":", color="k", lw=1, label="1.1 x strain (the example's plot.gpl)")
    ax.set_ylabel("stress [GPa]")
    ax.set_title(f"{name}: stress-strain curve, same LAMMPS binary")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right" if name.startswith("rubber") else "center right")
    styles = {"original": ("k", "-", "original settings"),
              "q0": ("C4", "-", "q1 = q2 = 0"), "hg0": ("C9", "-", "hg = 0"),
              "q0hg0": ("C2", "--", "q1 = q2 = hg = 0"),
              "q0hg0_fixeddt": ("C1", ":", "q1 = q2 = hg = 0, same fixed step")}
    for cfg, c in curves.items():
        (em, sm), (et, st) = c["machdyn"], c["tlsph"]
        top = min(em.max(), et.max())
        g = np.linspace(0.05 * top, top, 300)
        d = np.interp(g, et, st) - np.interp(g, em, sm)
        col, ls, lab = styles[cfg]
        bx.plot(g, d * 1e3, ls, color=col, label=lab)
    bx.axhline(0, color="0.5", lw=0.5)
    bx.set_xlabel("engineering strain")
    bx.set_ylabel("plugin - MACHDYN [MPa]")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    Path(png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--host", default="pypi")
    ap.add_argument("--examples", nargs="+", default=list(EXAMPLES))
    ap.add_argument("--steps", nargs="*", default=[], metavar="NAME=N")
    ap.add_argument("--no-variants", action="store_true", help="only the original settings")
    ap.add_argument("--out", default=str(ROOT / "build" / "machdyn-examples"))
    ap.add_argument("--png-dir", default=str(ROOT / "doc" / "img" / "machdyn-examples"))
    ap.add_argument("--build", default=None, help="plugin folder (default TLSPH_BUILD_DIR)")
    a = ap.parse_args(argv)
    steps = dict(s.split("=") for s in a.steps)
    out = Path(a.out)
    summary = {"host": a.host, "debian_src": str(debian_src()),
               "plugin": os.environ.get("TLSPH_BUILD_DIR", a.build or str(ROOT / "build" / a.host)),
               "examples": {}}
    for name in a.examples:
        if not example_input(name).is_file():
            sys.exit(f"compare.py: {example_input(name)} not found (DEBIAN_SRC)")
        n = int(steps[name]) if name in steps else None
        summary["examples"][name] = {}
        curves = {}
        for cfg in (("original",) if a.no_variants else CONFIGS):
            res, curves[cfg] = run_example(name, cfg, out / name / cfg, a.host, a.build, n)
            summary["examples"][name][cfg] = res
            d = res["at_strain"]
            print(f"{name} {cfg}: steps {res['steps']}, final strain "
                  f"{res['final_strain']['machdyn']:.5f} / {res['final_strain']['tlsph']:.5f}, "
                  f"RMS diff/max {res['rms_diff_rel_max_stress']:.2e}, "
                  f"max diff/max {res['max_diff_rel_max_stress']:.2e}; rel diff at strain "
                  + ", ".join(f"{x['strain']:g}: {x['rel_diff']:+.2e}" for x in d), flush=True)
        plot(name, summary["examples"][name], curves, Path(a.png_dir) / f"{name}.png")
    out.mkdir(parents=True, exist_ok=True)
    (out / "compare.json").write_text(json.dumps(summary, indent=1))
    print(f"wrote {out / 'compare.json'} and {a.png_dir}/NAME.png")


if __name__ == "__main__":
    main()
