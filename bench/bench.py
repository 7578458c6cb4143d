#!/usr/bin/env python3
"""Benchmark of the TLSPH plugin against MACHDYN (pair smd/tlsph) in the same LAMMPS binary.

Scene (both codes, same particles, material, support radius, time step and loading): an
elastic-plastic steel block (paper Table 2 steel), simple-cubic lattice at 1 mm, support
radius 2.01 mm (32 partners for an interior particle), the two end layers at each end
driven toward each other at 5 mm/ms, fixed time step 5e-5 ms, neighbor skin 0.5 mm.

  small: 12 x 12 x 24 = 3456 particles, 500 steps, 1 and 2 MPI ranks
  large: 30 x 30 x 60 = 54000 particles, 100 steps (MACHDYN 20), 1 and 2 ranks

Plugin effect variants (small block, 1 rank, each adds to the previous): elastic only;
+ plasticity (strength j2 0.5 0.002); + viscosity (viscosity 0.6 0); + hourglass
(hourglass 10). MACHDYN runs with plasticity and q1 = Hg = 0 (matches "+ plasticity") and
with q1 0.6, Hg 10 (matches "+ hourglass").

Every timing is repeated (default 3, in rounds that interleave all cases, so that a change
of machine load hits every case alike) and the minimum is kept. The speed figure is
particle-steps per second from LAMMPS's "Loop time" (the whole time-step loop: pair,
neighbor, comm, integration, output); the Pair section of the timing breakdown is recorded
too, and for 1-rank runs the CPU time of the loop (loop time x LAMMPS's "% CPU use"),
which is less sensitive to other jobs on a shared machine. Memory: LAMMPS's "Per MPI rank
memory allocation" line; bytes per particle are the marginal memory between the small and
the large block on 1 rank. Each host's runs use a copy of its plugin binary taken at the
start (OUT/HOST/plugin/), so a rebuild meanwhile does not mix versions.

Time to solution (summary.json `time_to_solution`, after the speed cases of the first host):
each code at a ladder of its own time-step safety factor (plugin `fix tlsph/integrate cfl`,
MACHDYN `fix smd/adjust_dt`: 0.1, 0.2, 0.3, 0.45, 0.6, 0.9) on accuracy.py's scenes with the
paper's settings (q1 0.6, Hg 10; MACHDYN matched as accuracy.py's baseline runs): the bar
(period error |T / T_exact - 1| <= 1e-3) and the frictionless upsetting (force error <= 5 %,
plugin only: MACHDYN's moving STL die does not load the billet, doc/machdyn-forging.md). Per
code the largest factor that meets the target and its CPU time (user + system of the LAMMPS
process), and MACHDYN CPU / plugin CPU at equal accuracy. With --forging also the quick
seamless pipe (examples/forging/run_case.py pipe --res quick --stop 50 -np 2) at cfl 0.3 (the
default) and 0.6, plugin only: wall and CPU time on 2 ranks and the peak punch force of each
(a few minutes per run).

  bench.py [--hosts pypi,debian] [--reps 3] [--out build/bench]   measure, write summary.json
           [--no-tts] [--forging] [--tts-reps N]
  bench.py --tts-only [--forging] [--plugin SO]   only the time to solution, merged into the
                                                  existing summary.json
  bench.py --scaling-only [--write-doc]   only the communication measurement and weak-scaling
                            estimate (bench/scaling.py), merged into the existing summary.json;
                            with --write-doc it rewrites that section of doc/performance.md only
  bench.py --write-doc [--out build/bench]    (re)write doc/performance.md from summary.json
"""
import argparse
import datetime
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import scaling    # noqa: E402  (bench/scaling.py)

ROOT = Path(__file__).resolve().parents[1]
MIB = 1024.0 * 1024.0

SMALL = (12, 12, 24)
LARGE = (30, 30, 60)
STEPS_SMALL = 500
STEPS_LARGE = 100
STEPS_LARGE_MACHDYN = 20

# plugin effect variants, cumulative: (name, pair_coeff tail)
PLUGIN_EFFECTS = [
    ("elastic", "strength elastic"),
    ("+plasticity", "strength j2 0.5 0.002"),
    ("+viscosity", "strength j2 0.5 0.002 viscosity 0.6 0"),
    ("+hourglass", "strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10"),
]
# an effect switched off by its keyword (value 0) must cost what leaving the keyword out does
DISABLED_TAIL = "strength j2 0.5 0.002 viscosity 0 0 hourglass 0"
# cost per particle-step against the problem size (plugin, full settings, 1 rank):
# cubes of about 10k, 100k and 500k particles, steps for about 4-5 M particle-steps each
SCALING = [((22, 22, 22), 400), ((46, 46, 46), 50), ((80, 80, 80), 10)]
# MACHDYN settings (q1, Hg) matched to the plugin variants
MACHDYN_MATCH = {"+plasticity": (0.0, 0.0), "+hourglass": (0.6, 10.0)}

COMMON_TOP = """units           si
dimension       3
atom_modify     map array
comm_modify     vel yes
neighbor        0.5 bin
neigh_modify    every 10 delay 0 check yes
lattice         sc 1.0 origin 0.5 0.5 0.5
region          box block 0 {nx} 0 {ny} 0 {nz} units box
create_box      1 box
create_atoms    1 box
"""
LOADING = """region          rtop block INF INF INF INF {ztop} INF units box
region          rbot block INF INF INF INF INF 2 units box
group           top region rtop
group           bot region rbot
"""


def plugin_input(nx, ny, nz, steps, coeff_tail):
    return (f"# TLSPH plugin benchmark: {nx} x {ny} x {nz} steel block, {steps} steps\n"
            "boundary        s s s\natom_style      atomic\nnewton          on\n"
            + COMMON_TOP.format(nx=nx, ny=ny, nz=nz) +
            "mass            1 7.7e-6\n"
            "pair_style      tlsph kernel spiky\n"
            f"pair_coeff      1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 eos log {coeff_tail}\n"
            "fix             state all tlsph/state\n"
            + LOADING.format(ztop=nz - 2) +
            "group           free subtract all top bot\n"
            "fix             movetop top move linear 0 0 -5.0\n"
            "fix             movebot bot move linear 0 0 5.0\n"
            "fix             integrate free tlsph/integrate\n"
            "timestep        5.0e-5\n"
            "compute         npart all reduce ave f_state[14]\n"
            "variable        yielded atom f_state[12]>0\n"
            "compute         nyield all reduce sum v_yielded\n"
            f"thermo          {steps}\n"
            "thermo_style    custom step time c_npart c_nyield\n"
            f"run             {steps}\n")


def machdyn_input(nx, ny, nz, steps, q1, hg):
    return (f"# MACHDYN benchmark: {nx} x {ny} x {nz} steel block, {steps} steps\n"
            "boundary        sm sm sm\natom_style      smd\nnewton          off\n"
            + COMMON_TOP.format(nx=nx, ny=ny, nz=nz) +
            "group           tlsph type 1\n"
            "set             group all volume 1.0\n"
            "set             group all smd/mass/density 7.7e-6\n"
            "set             group all diameter 2.01\n"
            "pair_style      smd/tlsph\n"
            f"pair_coeff      1 1 *COMMON 7.7e-6 210 0.3 {q1} 0 {hg} 1.0 "
            "*STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_LINEAR *END\n"
            + LOADING.format(ztop=nz - 2) +
            "fix             veltop top smd/setvel 0 0 -5.0\n"
            "fix             velbot bot smd/setvel 0 0 5.0\n"
            "fix             integrate tlsph smd/integrate_tlsph\n"
            "timestep        5.0e-5\n"
            "compute         p all smd/plastic/strain\n"
            "variable        yielded atom c_p>0\n"
            "compute         nyield all reduce sum v_yielded\n"
            f"thermo          {steps}\n"
            "thermo_style    custom step time c_nyield\n"
            f"run             {steps}\n")


# ---------------------------------------------------------------- running and parsing

def parse_log(text):
    out = {}
    m = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if m:
        out.update(loop_s=float(m.group(1)), ranks=int(m.group(2)), steps=int(m.group(3)),
                   atoms=int(m.group(4)))
    m = re.search(r"(\S+)% CPU use with", text)
    if m:
        out["cpu_percent"] = float(m.group(1))
    m = re.search(r"^Pair\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|", text, re.M)
    if m:
        out["pair_s"] = float(m.group(2))    # average over ranks
    m = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = (\S+) \| (\S+) \| (\S+)",
                  text)
    if m:
        out["mem_mb_per_rank_avg"] = float(m.group(2))
    m = re.search(r"average # of neighbors/particle in group tlsph = (\S+)", text)
    if m:
        out["partners_avg"] = float(m.group(1))
    m = re.search(r"^LAMMPS \((.*)\)", text, re.M)
    if m:
        out["lammps"] = m.group(1)
    # last thermo row: c_npart (plugin) and c_nyield
    lines = text.splitlines()
    heads = [i for i, l in enumerate(lines) if l.split()[:1] == ["Step"]]
    if heads:
        head = lines[heads[-1]].split()
        rows = []
        for l in lines[heads[-1] + 1:]:
            p = l.split()
            if len(p) != len(head):
                break
            try:
                rows.append([float(v) for v in p])
            except ValueError:
                break
        if rows:
            if "c_npart" in head:
                out["partners_avg"] = rows[0][head.index("c_npart")]
            if "c_nyield" in head:
                out["yielded_at_end"] = int(rows[-1][head.index("c_nyield")])
    return out


class Case:
    """One benchmark input; timed once per round (rounds interleave all cases of a host, so
    a change of machine load hits every case alike); the minimum over the rounds is kept."""

    def __init__(self, key, code, host, ranks, text, outdir):
        self.key, self.code, self.host, self.ranks = key, code, host, ranks
        self.build = outdir / host / "plugin"
        self.dir = outdir / host / key.replace(" ", "_")
        self.dir.mkdir(parents=True, exist_ok=True)
        (self.dir / "in.lmp").write_text(text)
        self.cmd = [str(ROOT / "tools" / "lmp"), "--host", host, "-np", str(ranks), "-in",
                    "in.lmp", "-log", "log.lammps", "-screen", "none"]
        self.loops, self.pairs, self.walls, self.cpus, self.info = [], [], [], [], {}

    def run_once(self):
        env = dict(os.environ, OMP_NUM_THREADS="1", TLSPH_BUILD_DIR=str(self.build))
        t0 = time.perf_counter()
        p = subprocess.run(self.cmd, cwd=self.dir, env=env, capture_output=True, text=True,
                           timeout=1200)
        wall = time.perf_counter() - t0
        logf = self.dir / "log.lammps"
        log = logf.read_text() if logf.exists() else ""
        if p.returncode != 0 or "Loop time" not in log:
            raise RuntimeError(f"{self.key} on {self.host} failed (rc {p.returncode}):\n"
                               + (p.stdout + p.stderr + log)[-3000:])
        self.info = parse_log(log)
        self.loops.append(self.info["loop_s"])
        self.pairs.append(self.info.get("pair_s", float("nan")))
        self.walls.append(wall)
        self.cpus.append(self.info.get("cpu_percent", float("nan")))

    def result(self):
        n, steps, info = self.info["atoms"], self.info["steps"], self.info
        lmin, pmin = min(self.loops), min(self.pairs)
        # CPU time of the loop per rank (LAMMPS's "% CPU use" x loop time): what the code
        # itself used, much less sensitive to other jobs taking turns on the cores
        lcpu = [l * c / 100.0 for l, c in zip(self.loops, self.cpus)]
        res = {
            "code": self.code, "host": self.host, "ranks": self.ranks, "particles": n,
            "steps": steps, "command": f"cd {self.dir} && " + " ".join(self.cmd),
            "input": str(self.dir / "in.lmp"),
            "loop_s": self.loops, "pair_s": self.pairs, "wall_s": self.walls,
            "loop_min_s": lmin, "pair_min_s": pmin,
            "particle_steps_per_s": n * steps / lmin,
            "particle_steps_per_s_pair": n * steps / pmin,
            "us_per_particle_step": 1e6 * lmin / (n * steps),
            "pair_fraction": pmin / lmin,
            "cpu_percent": self.cpus, "loop_cpu_s": lcpu, "loop_cpu_min_s": min(lcpu),
            "cpu_us_per_particle_step": 1e6 * min(lcpu) / (n * steps),
            "particle_steps_per_cpu_s": n * steps / min(lcpu),
            "mem_mb_per_rank": info.get("mem_mb_per_rank_avg"),
            "partners_avg": info.get("partners_avg"),
            "yielded_at_end": info.get("yielded_at_end"),
            "lammps": info.get("lammps"),
        }
        print(f"  {self.host:6s} {self.key:34s} {self.ranks} rank(s) {n:6d} particles: "
              f"{res['particle_steps_per_s'] / 1e6:7.3f} M particle-steps/s  (loop "
              + ", ".join(f"{t:.3f}" for t in self.loops) + " s)", flush=True)
        return res


def bench_host(host, outdir, reps):
    # every case runs the same snapshot of the plugin binary, immune to rebuilds meanwhile
    snap = outdir / host / "plugin"
    snap.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "build" / host / "tlsphplugin.so", snap / "tlsphplugin.so")
    cases = []
    nx, ny, nz = SMALL
    for name, tail in PLUGIN_EFFECTS:
        cases.append(Case(f"plugin small {name}", "plugin", host, 1,
                          plugin_input(nx, ny, nz, STEPS_SMALL, tail), outdir))
    for name, (q1, hg) in MACHDYN_MATCH.items():
        cases.append(Case(f"machdyn small {name}", "machdyn", host, 1,
                          machdyn_input(nx, ny, nz, STEPS_SMALL, q1, hg), outdir))
    cases.append(Case("plugin small +plasticity, effects 0", "plugin", host, 1,
                      plugin_input(nx, ny, nz, STEPS_SMALL, DISABLED_TAIL), outdir))
    full_tail = PLUGIN_EFFECTS[-1][1]
    q1, hg = MACHDYN_MATCH["+hourglass"]
    for (sx, sy, sz), steps in SCALING:
        cases.append(Case(f"plugin scaling {sx * sy * sz}", "plugin", host, 1,
                          plugin_input(sx, sy, sz, steps, full_tail), outdir))
    cases.append(Case("plugin small +hourglass 2 ranks", "plugin", host, 2,
                      plugin_input(nx, ny, nz, STEPS_SMALL, full_tail), outdir))
    cases.append(Case("machdyn small +hourglass 2 ranks", "machdyn", host, 2,
                      machdyn_input(nx, ny, nz, STEPS_SMALL, q1, hg), outdir))
    nx, ny, nz = LARGE
    for ranks in (1, 2):
        label = "1 rank" if ranks == 1 else f"{ranks} ranks"
        cases.append(Case(f"plugin large +hourglass {label}", "plugin", host, ranks,
                          plugin_input(nx, ny, nz, STEPS_LARGE, full_tail), outdir))
        cases.append(Case(f"machdyn large +hourglass {label}", "machdyn", host, ranks,
                          machdyn_input(nx, ny, nz, STEPS_LARGE_MACHDYN, q1, hg), outdir))
    for r in range(reps):
        t0 = time.perf_counter()
        for c in cases:
            c.run_once()
        print(f"  {host}: round {r + 1}/{reps} done ({time.perf_counter() - t0:.0f} s)",
              flush=True)
    return summarise({c.key: c.result() for c in cases})


def summarise(m):
    ps = lambda k: m[k]["particle_steps_per_s"]
    pc = lambda k: m[k]["particle_steps_per_cpu_s"]
    base = m["plugin small elastic"]["us_per_particle_step"]
    cbase = m["plugin small elastic"]["cpu_us_per_particle_step"]
    effects, prev, cprev = [], None, None
    for name, tail in PLUGIN_EFFECTS:
        r = m[f"plugin small {name}"]
        us, cus = r["us_per_particle_step"], r["cpu_us_per_particle_step"]
        effects.append({
            "variant": name, "pair_coeff": tail, "us_per_particle_step": us,
            "particle_steps_per_s": r["particle_steps_per_s"],
            "marginal_us_per_particle_step": None if prev is None else us - prev,
            "marginal_percent_of_elastic": None if prev is None else 100.0 * (us - prev) / base,
            "relative_to_elastic": us / base,
            "cpu_us_per_particle_step": cus,
            "marginal_cpu_us_per_particle_step": None if cprev is None else cus - cprev,
            "marginal_cpu_percent_of_elastic":
                None if cprev is None else 100.0 * (cus - cprev) / cbase,
        })
        prev, cprev = us, cus

    def mem_per_particle(code):
        s, l = m[f"{code} small +hourglass"], m[f"{code} large +hourglass 1 rank"]
        return (l["mem_mb_per_rank"] - s["mem_mb_per_rank"]) * MIB / \
            (l["particles"] - s["particles"])

    # cost per particle-step against size, 10k to 500k (the 54k block included)
    sizes = sorted([(v["particles"], v["cpu_us_per_particle_step"], v["us_per_particle_step"], k)
                    for k, v in m.items() if k.startswith("plugin scaling")
                    or k == "plugin large +hourglass 1 rank"])
    cpu_us = [c for _, c, _, _ in sizes]
    scaling = {
        "points": [{"particles": n, "cpu_us_per_particle_step": c, "us_per_particle_step": u,
                    "case": k} for n, c, u, k in sizes],
        "max_over_min_cpu": max(cpu_us) / min(cpu_us) if cpu_us else None,
        "target": "flat within 20 % from 10k to 500k particles (max/min <= 1.2)",
    }
    off, nokw = m["plugin small +plasticity, effects 0"], m["plugin small +plasticity"]
    disabled = {
        "pair_coeff": DISABLED_TAIL,
        "cpu_percent_over_keyword_left_out":
            100.0 * (off["cpu_us_per_particle_step"] / nokw["cpu_us_per_particle_step"] - 1.0),
        "loop_percent_over_keyword_left_out":
            100.0 * (off["us_per_particle_step"] / nokw["us_per_particle_step"] - 1.0),
        "target": "within 2 %",
    }
    return {
        "measurements": m,
        "scaling": scaling,
        "disabled_effects": disabled,
        "plugin_particle_steps_per_s": {
            "plasticity_q1_0_hg_0": ps("plugin small +plasticity"),
            "full_q1_0.6_hg_10": ps("plugin small +hourglass")},
        "machdyn_particle_steps_per_s": {
            "plasticity_q1_0_hg_0": ps("machdyn small +plasticity"),
            "full_q1_0.6_hg_10": ps("machdyn small +hourglass")},
        "ratio_plugin_over_machdyn": {
            "plasticity_q1_0_hg_0": ps("plugin small +plasticity") / ps("machdyn small +plasticity"),
            "full_q1_0.6_hg_10": ps("plugin small +hourglass") / ps("machdyn small +hourglass"),
            "full_2_ranks": ps("plugin small +hourglass 2 ranks") /
            ps("machdyn small +hourglass 2 ranks"),
            "full_large_1_rank": ps("plugin large +hourglass 1 rank") /
            ps("machdyn large +hourglass 1 rank"),
        },
        "ratio_plugin_over_machdyn_cpu_time": {
            "plasticity_q1_0_hg_0": pc("plugin small +plasticity") / pc("machdyn small +plasticity"),
            "full_q1_0.6_hg_10": pc("plugin small +hourglass") / pc("machdyn small +hourglass"),
            "full_large_1_rank": pc("plugin large +hourglass 1 rank") /
            pc("machdyn large +hourglass 1 rank"),
        },
        "speedup_2_ranks": {
            "plugin_small": ps("plugin small +hourglass 2 ranks") / ps("plugin small +hourglass"),
            "plugin_large": ps("plugin large +hourglass 2 ranks") / ps("plugin large +hourglass 1 rank"),
            "machdyn_small": ps("machdyn small +hourglass 2 ranks") / ps("machdyn small +hourglass"),
            "machdyn_large": ps("machdyn large +hourglass 2 ranks") /
            ps("machdyn large +hourglass 1 rank"),
        },
        "bytes_per_particle": {
            "plugin": mem_per_particle("plugin"),
            "machdyn": mem_per_particle("machdyn"),
            "method": "marginal LAMMPS 'Per MPI rank memory allocation' between the 3456- and "
                      "54000-particle blocks, 1 rank, full settings",
        },
        "plugin_effect_costs": effects,
    }


# ---------------------------------------------------------------- reporting

def fmt_table(summary):
    lines = []
    for host, h in summary["hosts"].items():
        lines.append(f"host {host} ({h['lammps']}):")
        r, s, b = h["ratio_plugin_over_machdyn"], h["speedup_2_ranks"], h["bytes_per_particle"]
        pp, mp = h["plugin_particle_steps_per_s"], h["machdyn_particle_steps_per_s"]
        rc, m = h["ratio_plugin_over_machdyn_cpu_time"], h["measurements"]
        lines.append(f"  {'M particle-steps/s (3456, 1 rank)':34s} {'plugin':>9s} {'MACHDYN':>9s}"
                     f" {'ratio':>7s} {'ratio(CPU time)':>16s}")
        for k, label in (("plasticity_q1_0_hg_0", "plasticity, q1 0, Hg 0"),
                         ("full_q1_0.6_hg_10", "plasticity, q1 0.6, Hg 10")):
            lines.append(f"  {label:34s} {pp[k] / 1e6:9.3f} {mp[k] / 1e6:9.3f} {r[k]:7.2f}"
                         f" {rc[k]:16.2f}")
        lines.append(f"  {'2-rank speedup (3456 / 54000)':40s} "
                     f"plugin {s['plugin_small']:.2f} / {s['plugin_large']:.2f}, "
                     f"MACHDYN {s['machdyn_small']:.2f} / {s['machdyn_large']:.2f}")
        lines.append(f"  {'bytes per particle':40s} plugin {b['plugin']:.0f}, "
                     f"MACHDYN {b['machdyn']:.0f}")
        if h.get("scaling"):
            lines.append("  CPU us per particle-step by size: " + ", ".join(
                f"{p['particles']}: {p['cpu_us_per_particle_step']:.3f}"
                for p in h["scaling"]["points"]) +
                f" (max/min {h['scaling']['max_over_min_cpu']:.2f})")
        if h.get("disabled_effects"):
            lines.append("  effects off by keyword vs left out: "
                         f"{h['disabled_effects']['cpu_percent_over_keyword_left_out']:+.1f} % CPU")
        if h.get("instructions_disabled_effects"):
            lines.append("  effects off by keyword vs left out, instructions executed: "
                         f"{h['instructions_disabled_effects']['percent_off_over_left_out']:+.4f} %")
        lines.append("  plugin effect costs, us per particle-step (marginal): loop time | CPU time")
        for e in h["plugin_effect_costs"]:
            marg = cmarg = ""
            if e["marginal_us_per_particle_step"] is not None:
                marg = (f"{e['marginal_us_per_particle_step']:+.4f} "
                        f"({e['marginal_percent_of_elastic']:+.1f}%)")
                cmarg = (f"{e['marginal_cpu_us_per_particle_step']:+.4f} "
                         f"({e['marginal_cpu_percent_of_elastic']:+.1f}%)")
            lines.append(f"    {e['variant']:14s} {e['us_per_particle_step']:.4f} {marg:18s} | "
                         f"{e['cpu_us_per_particle_step']:.4f} {cmarg}")
    return "\n".join(lines)


def write_doc(summary, path):
    L = []
    L.append("# Performance: TLSPH plugin vs MACHDYN\n")
    L.append("Generated by `bench/bench.py --write-doc` from `build/bench/summary.json` "
             f"(measured {summary['date']}); rerun with `make bench` and "
             "`tools/bench.sh --write-doc`. Do not edit the numbers by hand.\n")
    L.append(f"Machine: {summary['machine']['cpu']}, {summary['machine']['cores']} cores "
             f"({summary['machine']['platform']}). Every timing is the minimum of "
             f"{summary['reps']} repeats (the machine is shared and noisy).\n")
    L.append("## Scene\n")
    L.append("Both codes in the same LAMMPS binary, the same particles, material, support radius, "
             "time step and loading: a steel block (rho0 7.7e-6 kg/mm^3, E 210 GPa, nu 0.3, "
             "sigma_y 0.5 GPa, H 0.002 GPa), simple-cubic lattice at 1 mm, support radius 2.01 mm "
             "(32 partners for an interior particle; plugin `pair_style tlsph kernel spiky` "
             "`skr 2.01`, MACHDYN `set ... diameter 2.01`), the two end layers at each end driven "
             "toward each other at 5 mm/ms (plugin: `fix move`, MACHDYN: `fix smd/setvel`), fixed "
             "time step 5e-5 ms, `neighbor 0.5 bin`, `neigh_modify every 10 delay 0 check yes`. "
             f"Small block {SMALL[0]} x {SMALL[1]} x {SMALL[2]} = "
             f"{SMALL[0] * SMALL[1] * SMALL[2]} particles, {STEPS_SMALL} steps; large block "
             f"{LARGE[0]} x {LARGE[1]} x {LARGE[2]} = {LARGE[0] * LARGE[1] * LARGE[2]} "
             f"particles, {STEPS_LARGE} steps (MACHDYN {STEPS_LARGE_MACHDYN}).\n")
    L.append("Speed is particle-steps per second = particles x steps / **Loop time** (LAMMPS's "
             "time of the whole step loop: pair, neighbor, comm, integration, output; setup "
             "and the partner build are outside it). The Pair share of the loop is listed too. "
             "Memory is LAMMPS's `Per MPI rank memory allocation` line; bytes per particle are "
             "the marginal memory between the small and the large block on 1 rank.\n")
    L.append("On a machine shared with other jobs the wall-clock loop time also counts the time "
             "other processes had the core. For 1-rank runs the tables therefore also give the "
             "**CPU time** of the loop (loop time x LAMMPS's `% CPU use`), which counts only "
             "what the run itself used; the 2-rank speedups can only use the loop time.\n")
    for host, h in summary["hosts"].items():
        L.append(f"## Host {host}: LAMMPS {h['lammps']}\n")
        la = h.get("loadavg_1min_before_after")
        if la:
            L.append(f"1-minute load average before / after this host's runs: {la[0]:.2f} / "
                     f"{la[1]:.2f} (other jobs on the machine; a load near the core count "
                     "depresses above all the 2-rank numbers).")
            cores = summary["machine"]["cores"] or 1
            if max(la) > cores:
                L.append(f"**The load exceeded the {cores} cores during these runs:** the 2-rank "
                         "ranks got only part of a core each (see the CPU use of the 2-rank "
                         "commands below), so the 2-rank speedups are lower bounds, and the "
                         "effect costs are uncertain by tens of percent (compare the hosts).")
            L.append("")
        m = h["measurements"]
        pp, mp = h["plugin_particle_steps_per_s"], h["machdyn_particle_steps_per_s"]
        r, s, b = h["ratio_plugin_over_machdyn"], h["speedup_2_ranks"], h["bytes_per_particle"]
        rc = h["ratio_plugin_over_machdyn_cpu_time"]
        L.append("| settings | plugin [M particle-steps/s] | MACHDYN [M particle-steps/s] | "
                 "plugin / MACHDYN | plugin [M per CPU-s] | MACHDYN [M per CPU-s] | "
                 "plugin / MACHDYN (CPU time) |")
        L.append("|---|---:|---:|---:|---:|---:|---:|")

        def row(label, kp, km, ratio, rcpu):
            a, b_ = m[kp], m[km]
            cpu = "| | | |" if rcpu is None else (
                f"| {a['particle_steps_per_cpu_s'] / 1e6:.3f} | "
                f"{b_['particle_steps_per_cpu_s'] / 1e6:.3f} | {rcpu:.2f} |")
            L.append(f"| {label} | {a['particle_steps_per_s'] / 1e6:.3f} | "
                     f"{b_['particle_steps_per_s'] / 1e6:.3f} | {ratio:.2f} {cpu}")

        row("3456 particles, 1 rank: plasticity, q1 0, Hg 0", "plugin small +plasticity",
            "machdyn small +plasticity", r["plasticity_q1_0_hg_0"], rc["plasticity_q1_0_hg_0"])
        row("3456 particles, 1 rank: plasticity, q1 0.6, Hg 10", "plugin small +hourglass",
            "machdyn small +hourglass", r["full_q1_0.6_hg_10"], rc["full_q1_0.6_hg_10"])
        row("3456 particles, 2 ranks: same", "plugin small +hourglass 2 ranks",
            "machdyn small +hourglass 2 ranks", r["full_2_ranks"], None)
        row("54000 particles, 1 rank: same", "plugin large +hourglass 1 rank",
            "machdyn large +hourglass 1 rank", r["full_large_1_rank"], rc["full_large_1_rank"])
        L.append("")
        L.append("| 2-rank speedup (q1 0.6, Hg 10) | plugin | MACHDYN |")
        L.append("|---|---:|---:|")
        L.append(f"| 3456 particles | {s['plugin_small']:.2f} | {s['machdyn_small']:.2f} |")
        L.append(f"| 54000 particles | {s['plugin_large']:.2f} | {s['machdyn_large']:.2f} |")
        L.append("")
        L.append(f"Bytes per particle (marginal, 1 rank): plugin {b['plugin']:.0f}, "
                 f"MACHDYN {b['machdyn']:.0f}. Average partners per particle in the small "
                 f"block: plugin {m['plugin small +hourglass']['partners_avg']:.2f}, "
                 f"MACHDYN {m['machdyn small +hourglass']['partners_avg']:.2f}. Pair share of "
                 f"the loop: plugin {100 * m['plugin small +hourglass']['pair_fraction']:.0f}%, "
                 f"MACHDYN {100 * m['machdyn small +hourglass']['pair_fraction']:.0f}%. "
                 f"Particles with plastic strain at the end of the 3456-particle runs "
                 f"(q1 0.6, Hg 10): plugin {m['plugin small +hourglass']['yielded_at_end']}, "
                 f"MACHDYN {m['machdyn small +hourglass']['yielded_at_end']}; the "
                 f"{LARGE[0] * LARGE[1] * LARGE[2]}-particle runs are too short to yield "
                 f"({m['plugin large +hourglass 1 rank']['yielded_at_end']} and "
                 f"{m['machdyn large +hourglass 1 rank']['yielded_at_end']}).\n")
        sc = h.get("scaling")
        if sc:
            L.append("Cost per particle-step against the problem size (plugin, q1 0.6, Hg 10, "
                     "1 rank; target: " + sc["target"] + "):\n")
            L.append("| particles | CPU us per particle-step | loop us per particle-step |")
            L.append("|---:|---:|---:|")
            for pt in sc["points"]:
                L.append(f"| {pt['particles']} | {pt['cpu_us_per_particle_step']:.4f} | "
                         f"{pt['us_per_particle_step']:.4f} |")
            L.append(f"\nLargest over smallest CPU cost per particle-step: "
                     f"{sc['max_over_min_cpu']:.2f}.\n")
        de = h.get("disabled_effects")
        if de:
            L.append(f"An effect switched off by its keyword (`{de['pair_coeff']}`) against the "
                     f"keywords left out: {de['cpu_percent_over_keyword_left_out']:+.1f} % CPU "
                     f"time, {de['loop_percent_over_keyword_left_out']:+.1f} % loop time "
                     f"(target {de['target']}; the step's loops are compiled per effect set, so "
                     "the two runs execute the same code).\n")
        ic = h.get("instructions_disabled_effects")
        if ic:
            L.append(f"The same pair counted in instructions executed, which no other job on the "
                     f"machine can disturb (valgrind cachegrind, whole run, {ic['steps']} steps): "
                     f"{ic['left_out']['instructions']:,} with the keywords left out, "
                     f"{ic['off_by_keyword']['instructions']:,} with them off by keyword: "
                     f"{ic['percent_off_over_left_out']:+.4f} %.\n")
        pr = h.get("profile")
        if pr:
            L.append("Where the time goes (plugin, 3456 particles, q1 0.6, Hg 10, 1 rank; "
                     "share of `perf record` timer samples; `eval<FL>` is the step's particle "
                     "and bond loop, instantiated for the effects the scene uses):\n")
            L.append("| share of samples | object | function |")
            L.append("|---:|---|---|")
            for r in pr["top"]:
                L.append(f"| {r['percent']:.1f} % | {r['object']} | `{r['symbol']}` |")
            L.append("")
        L.append("Plugin effect costs (3456 particles, 1 rank, each row adds to the previous):\n")
        L.append("| variant | pair_coeff tail | loop: us per particle-step | marginal [us] | "
                 "marginal [% of elastic] | CPU: us per particle-step | marginal [us] | "
                 "marginal [% of elastic] |")
        L.append("|---|---|---:|---:|---:|---:|---:|---:|")
        for e in h["plugin_effect_costs"]:
            def fm(v, f):
                return "" if v is None else f.format(v)
            L.append(f"| {e['variant']} | `{e['pair_coeff']}` | "
                     f"{e['us_per_particle_step']:.4f} | "
                     f"{fm(e['marginal_us_per_particle_step'], '{:+.4f}')} | "
                     f"{fm(e['marginal_percent_of_elastic'], '{:+.1f}')} | "
                     f"{e['cpu_us_per_particle_step']:.4f} | "
                     f"{fm(e['marginal_cpu_us_per_particle_step'], '{:+.4f}')} | "
                     f"{fm(e['marginal_cpu_percent_of_elastic'], '{:+.1f}')} |")
        L.append("")
        L.append("Commands (`$REPO` is the repository root; each case runs in its own "
                 "directory under `build/bench/`, its input is `in.lmp` there, written by "
                 "bench.py):\n")
        L.append("```")
        for k, v in m.items():
            L.append(f"# {k}: loop time min {v['loop_min_s']:.3f} s of "
                     + ", ".join(f"{t:.3f}" for t in v["loop_s"]) + "; CPU use "
                     + ", ".join(f"{c:.0f}%" for c in v["cpu_percent"]))
            L.append(v["command"].replace(str(ROOT), "$REPO"))
        L.append("```\n")
    if summary.get("time_to_solution"):
        L += tts_doc(summary["time_to_solution"])
    if summary.get("weak_scaling"):
        L += scaling.doc(summary["weak_scaling"])
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("\n".join(L))


def profile(host, outdir):
    """Where the time goes: `perf record` (timer sampling) of the small block with q1 0.6,
    Hg 10 on 1 rank, the share of each function in the samples (None without perf)."""
    perf = shutil.which("perf")
    case = Case("profile", "plugin", host, 1, plugin_input(*SMALL, STEPS_SMALL,
                                                           PLUGIN_EFFECTS[-1][1]), outdir)
    case.build = outdir / host / "plugin"
    if perf is None:
        return None
    env = dict(os.environ, OMP_NUM_THREADS="1", TLSPH_BUILD_DIR=str(case.build))
    data = case.dir / "perf.data"
    rec = subprocess.run([perf, "record", "-q", "-o", str(data), "--"] + case.cmd, cwd=case.dir,
                         env=env, capture_output=True, text=True)
    if rec.returncode != 0:
        return None
    rep = subprocess.run([perf, "report", "-i", str(data), "--no-children", "--stdio",
                          "--sort", "dso,symbol"], capture_output=True, text=True)
    rows = []
    for line in rep.stdout.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+(\S+)\s+\[.\]\s+(.*)", line)
        if m:
            sym = re.sub(r"<.*>", "<...>", m.group(3)).strip()[:90].strip()
            rows.append({"percent": float(m.group(1)), "object": m.group(2), "symbol": sym})
    return {"command": "perf record -- " + " ".join(case.cmd) + f"  (in {case.dir})",
            "top": rows[:12]}


def instruction_counts(host, outdir, steps=100):
    """The disabled-effect check without timing noise: instructions executed (valgrind
    `--tool=cachegrind --cache-sim=no`, deterministic) by the whole run of the small block,
    effects off by keyword against the keywords left out (None without valgrind)."""
    vg = shutil.which("valgrind")
    if vg is None:
        return None
    hosts_env = scaling.hosts_env()
    res = {}
    for key, tail in (("left_out", PLUGIN_EFFECTS[1][1]), ("off_by_keyword", DISABLED_TAIL)):
        case = Case(f"instructions {key}", "plugin", host, 1,
                    plugin_input(*SMALL, steps, tail), outdir)
        env = dict(os.environ, OMP_NUM_THREADS="1", TLSPH_BUILD_DIR=str(case.build))
        exe, libdir = hosts_env[f"{host.upper()}_LMP"], hosts_env[f"{host.upper()}_LIBDIR"]
        env["LD_LIBRARY_PATH"] = libdir + ":" + env.get("LD_LIBRARY_PATH", "")
        env["LAMMPS_PLUGIN_PATH"] = str(case.build)
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        cmd = [vg, "--tool=cachegrind", "--cache-sim=no", "--cachegrind-out-file=/dev/null",
               exe, "-in", "in.lmp", "-log", "log.lammps", "-screen", "none"]
        p = subprocess.run(cmd, cwd=case.dir, env=env, capture_output=True, text=True)
        m = re.search(r"I\s+refs:\s+([\d,]+)", p.stderr)
        if p.returncode != 0 or not m:
            return None
        res[key] = {"instructions": int(m.group(1).replace(",", "")), "pair_coeff": tail,
                    "command": f"cd {case.dir} && " + " ".join(cmd)}
    res["percent_off_over_left_out"] = 100.0 * (res["off_by_keyword"]["instructions"] /
                                                res["left_out"]["instructions"] - 1.0)
    res["steps"] = steps
    return res


# ---------------------------------------------------------------- time to solution

# each code's own time-step safety factor: plugin fix tlsph/integrate cfl, MACHDYN
# fix smd/adjust_dt (it multiplies MACHDYN's own stability estimate: equal factors are not
# equal steps)
TTS_FACTORS = [0.1, 0.2, 0.3, 0.45, 0.6, 0.9]
# the accuracy target of each scene (accuracy.py's scenes and error measures)
TTS_TARGETS = {"bar": 1e-3, "upset": 0.05}
TTS_WHY_NOT_MACHDYN = {
    "upset": "MACHDYN's moving STL die (fix smd/wall_surface + smd/move_tri_surf) does not "
             "load the billet (doc/machdyn-forging.md): no force to score",
}
# plugin variants run besides the paper's settings (name: (changes, why)): at the paper's
# settings the upsetting force error stays above 5 % at every factor (the viscous overstress
# of q1 0.6 at the sped-up press and the first particle layer at each die,
# doc/accuracy-cost.md); with the dies' load at the particles' surface points (accuracy.py's
# surf=1: fix tlsph/die surface yes, as the forging examples' default method) the same q1 0.6,
# Hg 10 meet it
TTS_VARIANTS = {"upset": {"surf=1": (dict(surf=1), "q1 0.6, Hg 10, the dies' load at the "
                                     "particles' surface points: fix tlsph/die surface yes")}}
# the forging scene: the quick seamless pipe to 50 % of its stroke, plugin only
TTS_FORGING = dict(case="pipe", res="quick", stop=50.0, ranks=2, factors=[0.3, 0.6])


def _tts_ladder(acc, scene, code, host, outdir, build, factors, reps, extra=None, prefix=""):
    """One code's ladder of time-step factors on an accuracy.py scene: error, CPU s of the
    LAMMPS process (minimum over reps), pass/fail against the scene's target."""
    target = TTS_TARGETS[scene.name]
    ladder = []
    for f in factors:
        p = dict(scene.base, **(extra or {}), cfl=f)
        label = f"{prefix}cfl={f}"
        recs = [acc.run_one(scene, code, label, p, host, outdir, build)
                for _ in range(reps)]
        r = recs[0]
        item = dict(factor=f, error=r.get("error"), signed=r.get("signed"),
                    cpu_s=min(x["cpu_s"] for x in recs), cpu_s_all=[x["cpu_s"] for x in recs],
                    wall_s=min(x["wall_s"] for x in recs), steps=r.get("steps"),
                    particles=r.get("atoms"), failed=r.get("failed"),
                    run_dir=str(outdir / "runs" / acc.key_of(scene.name, code, label)))
        item["pass"] = bool(item["error"] is not None and item["error"] <= target)
        ladder.append(item)
        e = "failed: " + str(item["failed"]) if item["error"] is None else f"error {item['error']:.3g}"
        print(f"  tts {scene.name:5s} {code:7s} {prefix}factor {f:<4g}: {e}, CPU {item['cpu_s']:.2f} s"
              f" -> {'pass' if item['pass'] else 'FAIL'}", flush=True)
    good = [it for it in ladder if it["pass"]]
    chosen = max(good, key=lambda it: it["factor"]) if good else None
    cheapest = min(good, key=lambda it: it["cpu_s"]) if good else None
    return dict(factor_keyword="cfl (fix tlsph/integrate)" if code == "plugin"
                else "smd/adjust_dt", ladder=ladder, changes=extra or {},
                chosen=None if chosen is None else
                dict(factor=chosen["factor"], error=chosen["error"], cpu_s=chosen["cpu_s"]),
                cheapest_passing=None if cheapest is None else
                dict(factor=cheapest["factor"], error=cheapest["error"], cpu_s=cheapest["cpu_s"]))


def _cpu_use(rundir):
    """LAMMPS's "% CPU use" of the (last) run loop in rundir/log.lammps, or None."""
    log = Path(rundir) / "log.lammps"
    m = re.findall(r"(\S+)% CPU use with", log.read_text()) if log.exists() else []
    return float(m[-1]) if m else None


def _tts_forging(host, outdir, build):
    """The quick pipe (examples/forging/run_case.py pipe --res quick --stop 50 -np 2) at each
    factor of TTS_FORGING: wall and CPU time (user + system of the LAMMPS processes, both
    ranks), peak punch force, and the force difference against the first factor."""
    import resource
    import numpy as np
    sys.path.insert(0, str(ROOT / "examples" / "forging"))
    import forging as fg
    import run_case
    cfg = TTS_FORGING
    case = run_case.load_case(cfg["case"])
    runs, curves = [], {}
    for f in cfg["factors"]:
        rundir = outdir / "tts" / f"forging_{cfg['case']}" / f"cfl={f}"
        print(f"  tts forging {cfg['case']} cfl {f} ({cfg['ranks']} ranks, to "
              f"{cfg['stop']:g} % of the stroke) ...", flush=True)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        old = os.environ.get("TLSPH_BUILD_DIR")
        os.environ["TLSPH_BUILD_DIR"] = str(build)
        failed = None
        try:
            info = run_case.run(case, cfg["res"], host, cfg["ranks"], rundir, stop=cfg["stop"],
                                quiet=True, over={"cfl": f})
        except SystemExit as exc:
            failed, info = str(exc)[:200], {}
        finally:
            if old is None:
                del os.environ["TLSPH_BUILD_DIR"]
            else:
                os.environ["TLSPH_BUILD_DIR"] = old
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        rec = dict(factor=f, failed=failed, wall_s=info.get("wall_time_s"),
                   wall_s_with_dies=time.perf_counter() - t0,
                   cpu_s=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                   run_dir=str(rundir),
                   command=(f"{sys.executable} examples/forging/run_case.py {cfg['case']} --res "
                            f"{cfg['res']} --stop {cfg['stop']:g} -np {cfg['ranks']} "
                            f"--host {host} --var cfl={f} --out {rundir}"))
        if not failed:
            facts = run_case.log_facts(rundir)
            d = fg.read_csv(rundir / "force_stroke.csv")
            curves[f] = d
            rec.update(particles=facts["particles"], steps=facts["steps"],
                       loop_s=facts["loop_time_s"], cpu_use_percent=_cpu_use(rundir),
                       stroke_mm=float(d["stroke_mm"].max()),
                       peak_force_kN=float(np.max(np.abs(d["force_kN"]))),
                       method=info.get("method"))
            print(f"    wall {rec['wall_s']:.0f} s, CPU {rec['cpu_s']:.0f} s, {rec['steps']} "
                  f"steps, peak force {rec['peak_force_kN']:.1f} kN", flush=True)
        runs.append(rec)
    out = dict(case=cfg["case"], res=cfg["res"], stop_pct=cfg["stop"], ranks=cfg["ranks"],
               code="plugin", runs=runs, time_to_solution_ratio=None,
               machdyn="MACHDYN not run: its moving STL dies do not load a billet, "
                       "doc/machdyn-forging.md")
    ref, alt = (runs[0], runs[-1]) if len(runs) > 1 else (None, None)
    if ref and not ref["failed"] and not alt["failed"]:
        out["peak_force_difference_percent"] = 100.0 * (alt["peak_force_kN"] /
                                                        ref["peak_force_kN"] - 1.0)
        # the force curves compared as a press log shows them: mean force over 0.25 mm
        a, b = curves[ref["factor"]], curves[alt["factor"]]
        s_end = min(a["stroke_mm"].max(), b["stroke_mm"].max())
        edges = np.arange(0.0, s_end + 1e-9, 0.25)

        def binned(d):
            s, fz = d["stroke_mm"], np.abs(d["force_kN"])
            return np.array([fz[(s >= lo) & (s < hi)].mean() if ((s >= lo) & (s < hi)).any()
                             else np.nan for lo, hi in zip(edges[:-1], edges[1:])])
        fa, fb = binned(a), binned(b)
        ok = np.isfinite(fa) & np.isfinite(fb)
        if ok.any():
            diff = (fb[ok] - fa[ok]) / np.nanmax(fa)
            out["curve_difference_percent_of_peak"] = float(100.0 * np.abs(diff).max())
        out["cpu_ratio"] = ref["cpu_s"] / alt["cpu_s"]
        out["wall_ratio"] = ref["wall_s"] / alt["wall_s"]
        out["compared"] = f"cfl {alt['factor']} against cfl {ref['factor']} (the default)"
    return out


def time_to_solution(host, outdir, plugin, reps=1, forging=False, factors=None):
    """Time to solution: each code at a ladder of its own time-step factor on accuracy.py's
    bar and upset scenes (the paper's settings q1 0.6, Hg 10; MACHDYN with the matching
    settings, as accuracy.py's baseline runs); the largest factor that meets the scene's
    target, its CPU time, and MACHDYN CPU / plugin CPU at equal accuracy. With forging, the
    quick pipe at cfl 0.3 and 0.6 (plugin only)."""
    sys.path.insert(0, str(ROOT / "bench"))
    import accuracy as acc
    factors = factors or TTS_FACTORS
    tdir = outdir / "tts"
    build = tdir / "plugin"
    build.mkdir(parents=True, exist_ok=True)
    shutil.copy2(plugin, build / "tlsphplugin.so")
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    res = dict(date=datetime.datetime.now().isoformat(timespec="seconds"), host=host,
               plugin=str(plugin), factors=factors, reps=reps,
               cpu_time="user + system CPU s of the LAMMPS process (accuracy.py's wait4), "
                        f"minimum over {reps} run(s)",
               chosen="the largest factor whose result meets the target", scenes={})
    for name in ("bar", "upset"):
        scene = acc.SCENES[name]
        sc = dict(target=TTS_TARGETS[name], error=scene.error_label, answer=scene.answer,
                  settings={k: v for k, v in scene.base.items() if k != "cfl"}, codes={})
        for code in ("plugin", "machdyn"):
            if code in scene.codes:
                sc["codes"][code] = _tts_ladder(acc, scene, code, host, tdir, build,
                                                factors, reps)
            else:
                sc["codes"][code] = dict(not_run=TTS_WHY_NOT_MACHDYN.get(name, "no input"))
        for vname, (change, why) in TTS_VARIANTS.get(name, {}).items():
            sc.setdefault("variants", {})[vname] = dict(
                _tts_ladder(acc, scene, "plugin", host, tdir, build, factors, reps,
                            extra=change, prefix=vname + " "), why=why)
        cp, cm = (sc["codes"][c].get("chosen") for c in ("plugin", "machdyn"))
        sc["time_to_solution_ratio"] = cm["cpu_s"] / cp["cpu_s"] if cp and cm else None
        res["scenes"][name] = sc
    res["loadavg_1min_before_after"] = [load0, os.getloadavg()[0]]
    if forging:
        f0 = os.getloadavg()[0]
        fo = _tts_forging(host, outdir, build)
        fo["loadavg_1min_before_after"] = [f0, os.getloadavg()[0]]
        fo["date"] = datetime.datetime.now().isoformat(timespec="seconds")
        res["scenes"]["forging_pipe"] = fo
    res["wall_s"] = time.perf_counter() - t0
    return res


def fmt_tts(t):
    lines = [f"time to solution (host {t['host']}, CPU s of the LAMMPS process):"]
    for name, sc in t["scenes"].items():
        if name == "forging_pipe":
            for r in sc["runs"]:
                lines.append(f"  forging pipe cfl {r['factor']}: " + (
                    f"failed {r['failed']}" if r["failed"] else
                    f"wall {r['wall_s']:.0f} s, CPU {r['cpu_s']:.0f} s, "
                    f"peak force {r['peak_force_kN']:.1f} kN"))
            if "peak_force_difference_percent" in sc:
                lines.append(f"  forging pipe {sc['compared']}: peak force "
                             f"{sc['peak_force_difference_percent']:+.2f} %, CPU x "
                             f"{1 / sc['cpu_ratio']:.2f}")
            continue
        for code, c in sc["codes"].items():
            if "not_run" in c:
                lines.append(f"  {name:5s} {code:7s} not run: {c['not_run']}")
                continue
            ch = c["chosen"]
            lines.append(f"  {name:5s} {code:7s} target {sc['target']:g}: " + (
                "no factor meets it" if ch is None else
                f"largest factor {ch['factor']:g} (error {ch['error']:.3g}, "
                f"CPU {ch['cpu_s']:.2f} s)"))
        for vname, c in sc.get("variants", {}).items():
            ch = c["chosen"]
            lines.append(f"  {name:5s} plugin {vname} target {sc['target']:g}: " + (
                "no factor meets it" if ch is None else
                f"largest factor {ch['factor']:g} (error {ch['error']:.3g}, "
                f"CPU {ch['cpu_s']:.2f} s)"))
        r = sc["time_to_solution_ratio"]
        lines.append(f"  {name:5s} MACHDYN CPU / plugin CPU at equal accuracy: "
                     + ("-" if r is None else f"{r:.2f}"))
    return "\n".join(lines)


def fmt_pct(v):
    return "-" if v is None else f"{100 * v:.1f} %"


def tts_doc(t):
    """The time-to-solution section of doc/performance.md."""
    L = ["## Time to solution at equal accuracy\n"]
    L.append(f"Measured {t['date']} on host {t['host']} by `bench/bench.py` (`make bench`; "
             "`bench.py --tts-only [--forging]` reruns only this part and merges it into "
             "`build/bench/summary.json`). A code's speed per step says little if it needs more "
             "steps: here each code runs accuracy.py's scenes ([accuracy-cost.md]"
             "(accuracy-cost.md)) at a ladder of its own time-step safety factor (plugin: "
             "`fix tlsph/integrate cfl`; MACHDYN: `fix smd/adjust_dt`, which multiplies "
             "MACHDYN's own stability estimate, so equal factors are not equal steps), with the "
             "paper's settings (q1 0.6, Hg 10, skr 2.01; MACHDYN with the same q1, Hg and "
             "support, as accuracy.py's baseline runs), and the table takes the **largest "
             "factor whose result meets the target** and its CPU time (user + system of the "
             f"LAMMPS process, minimum of {t['reps']} run(s), 1 rank). 1-minute load average "
             f"before / after: {t['loadavg_1min_before_after'][0]:.2f} / "
             f"{t['loadavg_1min_before_after'][1]:.2f} on "
             f"{os.cpu_count()} cores (CPU time counts only what the run used, but a loaded "
             "machine still slows it through shared caches).\n")
    L.append("| scene | target | plugin: factor | error | steps | CPU s | MACHDYN: factor | "
             "error | steps | CPU s | MACHDYN CPU / plugin CPU |")
    L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    words = []

    def rows():    # (scene, row label, plugin ladder, MACHDYN ladder, ratio)
        for name in ("bar", "upset"):
            sc = t["scenes"].get(name)
            if not sc:
                continue
            yield name, name, sc["codes"]["plugin"], sc["codes"]["machdyn"], \
                sc["time_to_solution_ratio"]
            for vname, v in sc.get("variants", {}).items():
                yield name, f"{name}, {vname}: {v['why']}", v, None, None

    def cell(c):
        if c is None:
            return "see above | | | "
        if "not_run" in c:
            return "not run | | | "
        if c["chosen"] is None:
            return "none passes | | | "
        ch = c["chosen"]
        st = next(it["steps"] for it in c["ladder"] if it["factor"] == ch["factor"])
        return f"{ch['factor']:g} | {ch['error']:.3g} | {st} | {ch['cpu_s']:.2f}"
    for name, label, cp, cm, r in rows():
        sc = t["scenes"][name]
        tgt = ("period error <= " if name == "bar" else "force error <= ") + f"{sc['target']:g}"
        L.append(f"| {label} | {tgt} | {cell(cp)} | {cell(cm)} | "
                 f"{'-' if r is None else f'{r:.1f}'} |")
    L.append("")
    L.append("Every run of the ladders (error; CPU s; pass or FAIL against the target):\n")
    fac = t["factors"]
    L.append("| scene | code | " + " | ".join(f"{f:g}" for f in fac) + " |")
    L.append("|---|---|" + "---:|" * len(fac))
    fails = []
    for name, label, cp, cm, r in rows():
        for code, c in (("plugin", cp), ("machdyn", cm)):
            if c is None:
                continue
            tag = code if label == name else f"{code} {label.split(':')[0].split(', ')[1]}"
            if "not_run" in c:
                L.append(f"| {name} | {tag} | " + f"not run: {c['not_run']} |"
                         + " |" * (len(fac) - 1))
                continue
            cells = []
            for it in c["ladder"]:
                if it["error"] is None:
                    why = "no period" if "measurement" in str(it["failed"]) else "error stop"
                    cells.append(f"failed ({why}); {it['cpu_s']:.2f}")
                    fails.append(f"{name} {tag} {it['factor']:g}: {it['failed']}")
                else:
                    cells.append(f"{it['error']:.3g}; {it['cpu_s']:.2f}; "
                                 f"{'pass' if it['pass'] else 'FAIL'}")
            L.append(f"| {name} | {tag} | " + " | ".join(cells) + " |")
    L.append("")
    if fails:
        L.append("Failed runs: " + "; ".join(f"`{f}`" for f in fails) + ".\n")
    fp = t["scenes"].get("forging_pipe")
    if fp:
        L.append(f"Forging: the quick seamless pipe (`examples/forging/run_case.py "
                 f"{fp['case']} --res {fp['res']} --stop {fp['stop_pct']:g} -np "
                 f"{fp['ranks']} --var cfl=F`, the case's default method "
                 f"`{fp['runs'][0].get('method')}`) to "
                 f"{fp['stop_pct']:g} % of its stroke, plugin only ({fp['machdyn']}). Wall "
                 f"time is LAMMPS's, CPU time is user + system of the LAMMPS processes of both "
                 f"ranks, CPU use is LAMMPS's `% CPU use` of the loop per rank (below 100 % "
                 f"where other jobs had the cores); 1-minute load average before / after: "
                 f"{fp['loadavg_1min_before_after'][0]:.2f} / "
                 f"{fp['loadavg_1min_before_after'][1]:.2f} (measured {fp['date']}).\n")
        L.append("| cfl | particles | steps | stroke [mm] | wall s | CPU s (2 ranks) | "
                 "CPU use per rank | peak punch force [kN] |")
        L.append("|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in fp["runs"]:
            if r["failed"]:
                L.append(f"| {r['factor']:g} | failed: {r['failed']} | | | | | | |")
            else:
                cu = r.get("cpu_use_percent")
                L.append(f"| {r['factor']:g} | {r['particles']} | {r['steps']} | "
                         f"{r['stroke_mm']:.2f} | {r['wall_s']:.0f} | {r['cpu_s']:.0f} | "
                         f"{'-' if cu is None else f'{cu:.0f} %'} | "
                         f"{r['peak_force_kN']:.1f} |")
        L.append("")
        if "peak_force_difference_percent" in fp:
            L.append(f"{fp['compared']}: peak force {fp['peak_force_difference_percent']:+.2f} %, "
                     f"force curve (mean over 0.25 mm of stroke) at most "
                     f"{fp.get('curve_difference_percent_of_peak', float('nan')):.2f} % of the "
                     f"peak apart, for {1 / fp['cpu_ratio']:.2f} x the CPU time and "
                     f"{1 / fp['wall_ratio']:.2f} x the wall time"
                     + ("" if abs((fp["runs"][0].get("cpu_use_percent") or 0)
                                  - (fp["runs"][-1].get("cpu_use_percent") or 0)) < 10 else
                        " (the two ran at different CPU use, so the CPU time is the figure to "
                        "compare)") + ".\n")
    # the paragraph: what it shows, from the numbers
    bar, up = t["scenes"].get("bar"), t["scenes"].get("upset")
    if bar:
        cp, cm = bar["codes"]["plugin"].get("chosen"), bar["codes"]["machdyn"].get("chosen")
        if cp and cm:
            sp = next(it["steps"] for it in bar["codes"]["plugin"]["ladder"]
                      if it["factor"] == cp["factor"])
            sm = next(it["steps"] for it in bar["codes"]["machdyn"]["ladder"]
                      if it["factor"] == cm["factor"])
            words.append(
                f"on the bar the plugin meets the {bar['target']:g} period target up to "
                f"cfl {cp['factor']:g} ({sp} steps, {cp['cpu_s']:.2f} CPU s), MACHDYN only up "
                f"to smd/adjust_dt {cm['factor']:g} ({sm} steps, {cm['cpu_s']:.2f} CPU s): at "
                f"equal accuracy MACHDYN takes {bar['time_to_solution_ratio']:.1f} x the "
                f"plugin's CPU time, from {sm / sp:.2f} x the steps at "
                f"{(cm['cpu_s'] / sm) / (cp['cpu_s'] / sp):.2f} x the CPU time per step "
                "(whole run, setup included)")
        elif cp:
            words.append(f"on the bar the plugin meets the {bar['target']:g} target up to cfl "
                         f"{cp['factor']:g} ({cp['cpu_s']:.2f} CPU s); no MACHDYN factor does")
    if up:
        cp = up["codes"]["plugin"].get("chosen")
        best = min((it["error"] for it in up["codes"]["plugin"]["ladder"]
                    if it["error"] is not None), default=None)
        if cp:
            w = (f"in the frictionless upsetting the plugin meets the {100 * up['target']:g} % "
                 f"force target up to cfl {cp['factor']:g} ({cp['cpu_s']:.2f} CPU s)")
        else:
            w = (f"in the frictionless upsetting no factor brings the paper's settings under "
                 f"the {100 * up['target']:g} % force target (best {fmt_pct(best)}, the same "
                 "at every factor: the error is not the time step's)")
        for vname, v in up.get("variants", {}).items():
            vc, ve = v.get("chosen"), v.get("cheapest_passing")
            w += (f"; with the dies' load at the particles' surface points ({vname}) the same "
                  f"q1 0.6, Hg 10 " + (f"meet it up to cfl {vc['factor']:g} ({vc['cpu_s']:.2f} "
                                        f"CPU s, error {fmt_pct(vc['error'])})" if vc else
                                        "do not meet it either"))
            if vc and ve and ve["factor"] != vc["factor"]:
                st = {it["factor"]: it["steps"] for it in v["ladder"]}
                if st[ve["factor"]] == st[vc["factor"]]:
                    w += (f"; cfl {ve['factor']:g} takes the same {st[vc['factor']]} steps "
                          f"({ve['cpu_s']:.2f} CPU s): there the step is set by the damping "
                          "limit of viscosity and hourglass control, not by the factor "
                          "(accuracy-cost.md)")
                else:
                    w += (f"; the cheapest passing run is cfl {ve['factor']:g} "
                          f"({ve['cpu_s']:.2f} CPU s)")
        words.append(w + "; MACHDYN cannot run this scene (its moving STL die does not load "
                     "the billet, [machdyn-forging.md](machdyn-forging.md)), so there is no "
                     "ratio")
    if fp and "peak_force_difference_percent" in fp:
        words.append(
            f"in the forging pipe, cfl {fp['runs'][-1]['factor']:g} changes the peak punch "
            f"force by {fp['peak_force_difference_percent']:+.1f} % against the default "
            f"cfl {fp['runs'][0]['factor']:g} for {1 / fp['cpu_ratio']:.2f} x the CPU time")
    if words:
        L.append("What it shows: " + "; ".join(words) + ". The chosen factor is the largest "
                 "one that passes on the ladder, not a tuned optimum: a factor between two "
                 "rungs may do as well.\n")
    return L


def machine():
    cpu = platform.processor() or ""
    try:
        for l in Path("/proc/cpuinfo").read_text().splitlines():
            if l.startswith("model name"):
                cpu = l.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "platform": platform.platform()}


def run_tts(summary, host, out, a, plugin=None):
    """Run the time-to-solution part into summary["time_to_solution"], keeping an earlier
    forging result when the forging runs are not repeated. The plugin: --plugin, else the
    given one (the speed cases' snapshot), else build/HOST/tlsphplugin.so."""
    plugin = Path(a.plugin) if a.plugin else (plugin or ROOT / "build" / host / "tlsphplugin.so")
    prev = (summary.get("time_to_solution") or {}).get("scenes", {}).get("forging_pipe")
    print(f"time to solution on host {host} (factors {TTS_FACTORS}"
          + (", forging pipe" if a.forging else "") + ") ...", flush=True)
    t = time_to_solution(host, out, plugin, reps=max(1, a.tts_reps), forging=a.forging)
    if not a.forging and prev:
        t["scenes"]["forging_pipe"] = prev
    summary["time_to_solution"] = t


def run_scaling(summary, out):
    """bench/scaling.py on the large block with the paper's settings and with the forging
    method (host pypi, its plugin build), the compute cost of the model from this summary's
    1-rank large block, and the quick forging runs found under build/forging for the
    paper-resolution estimate."""
    print("communication per step on 1, 2, 4 ranks (bench/scaling.py) ...", flush=True)
    runs = sorted((ROOT / "build" / "forging").glob("*-quick/summary.json"))
    large = (summary.get("hosts", {}).get("pypi", {}).get("measurements", {})
             .get("plugin large +hourglass 1 rank"))
    forging = "strength j2 0.5 0.002 viscosity 0.6 0 switch hourglass 1 consistency 0.3"
    scenes = {
        "the paper's settings (q1 0.6, Hg 10)":
            lambda steps: plugin_input(*LARGE, steps, PLUGIN_EFFECTS[-1][1]),
        "the forging examples' method surface (viscosity switch, Hg 1, consistency 0.3) and "
        "a neighbour build every 10 steps":
            lambda steps: plugin_input(*LARGE, steps, forging).replace(
                "every 10 delay 0 check yes", "every 10 delay 0 check no")}
    summary["weak_scaling"] = scaling.measure(
        out, ROOT / "build" / "pypi", scenes,
        cutghost=1.5 * 2.01 + 0.5, l0=1.0, face_area=LARGE[0] * LARGE[1], forging_runs=runs,
        compute_cost=large["us_per_particle_step"] * 1e-6 if large else None)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--hosts", default=None,
                    help="comma-separated hosts (default: every host with a plugin build)")
    ap.add_argument("--reps", type=int, default=3, help="repeats per timing (minimum kept)")
    ap.add_argument("--out", default=str(ROOT / "build" / "bench"))
    ap.add_argument("--write-doc", action="store_true",
                    help="write doc/performance.md from OUT/summary.json (runs nothing "
                         "unless --run is given too)")
    ap.add_argument("--run", action="store_true", help="with --write-doc: measure first")
    ap.add_argument("--doc", default=str(ROOT / "doc" / "performance.md"))
    ap.add_argument("--no-tts", action="store_true",
                    help="skip the time-to-solution ladders (bar, upset; an earlier result in "
                         "summary.json is kept)")
    ap.add_argument("--tts-only", action="store_true",
                    help="run only the time-to-solution part and merge it into OUT/summary.json")
    ap.add_argument("--forging", action="store_true",
                    help="time to solution: also the quick pipe at cfl 0.3 and 0.6 (2 ranks, "
                         "minutes); without it an earlier forging result in summary.json is kept")
    ap.add_argument("--scaling-only", action="store_true",
                    help="run only the communication measurement and weak-scaling estimate "
                         "and merge it into OUT/summary.json")
    ap.add_argument("--no-scaling", action="store_true",
                    help="skip the communication measurement (an earlier result is kept)")
    ap.add_argument("--tts-reps", type=int, default=1,
                    help="runs per ladder point (minimum CPU time kept)")
    ap.add_argument("--plugin", default=None,
                    help="plugin binary for the time-to-solution runs (copied first; default "
                         "build/HOST/tlsphplugin.so of the first host)")
    a = ap.parse_args(argv)
    out = Path(a.out).resolve()
    summary_path = out / "summary.json"

    if a.scaling_only:
        summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
        run_scaling(summary, out)
        out.mkdir(parents=True, exist_ok=True)
        summary_path.write_text(json.dumps(summary, indent=2) + "\n")
        print(f"merged weak_scaling into {summary_path}")
        if a.write_doc:    # this section only; the rest of the doc keeps its measurements
            scaling.write_section(summary["weak_scaling"], a.doc)
            print(f"wrote the weak-scaling section of {a.doc}")
            return 0
    elif a.tts_only:
        host = (a.hosts or "pypi").split(",")[0]
        summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
        run_tts(summary, host, out, a)
        out.mkdir(parents=True, exist_ok=True)
        summary_path.write_text(json.dumps(summary, indent=2) + "\n")
        print(f"\n{fmt_tts(summary['time_to_solution'])}\n\nmerged time_to_solution into "
              f"{summary_path}")
    elif not a.write_doc or a.run:
        if a.hosts:
            hosts = a.hosts.split(",")
        else:
            hosts = [h for h in ("pypi", "debian")
                     if (ROOT / "build" / h / "tlsphplugin.so").exists()] or ["pypi"]
        if a.reps < 1:
            ap.error("--reps must be >= 1")
        summary = {"date": datetime.datetime.now().isoformat(timespec="seconds"),
                   "machine": machine(), "reps": a.reps,
                   "timing": "particle-steps/s from the minimum LAMMPS Loop time over the "
                             "repeats; Pair section time (average over ranks) recorded as "
                             "pair_s / particle_steps_per_s_pair",
                   "hosts": {}}
        t0 = time.perf_counter()
        for h in hosts:
            print(f"benchmarking host {h} ({a.reps} repeats per timing) ...", flush=True)
            load = os.getloadavg()
            hs = bench_host(h, out, a.reps)
            hs["profile"] = profile(h, out)
            hs["instructions_disabled_effects"] = instruction_counts(h, out)
            hs["loadavg_1min_before_after"] = [load[0], os.getloadavg()[0]]
            hs["lammps"] = next(v["lammps"] for v in hs["measurements"].values())
            summary["hosts"][h] = hs
        summary["total_wall_s"] = time.perf_counter() - t0
        # an earlier time to solution is kept (its own date) when it is not rerun
        old = json.loads(summary_path.read_text()) if summary_path.exists() else {}
        if old.get("time_to_solution"):
            summary["time_to_solution"] = old["time_to_solution"]
        if old.get("weak_scaling"):
            summary["weak_scaling"] = old["weak_scaling"]
        if not a.no_scaling:
            run_scaling(summary, out)
        if not a.no_tts:
            run_tts(summary, hosts[0], out, a, out / hosts[0] / "plugin" / "tlsphplugin.so")
        out.mkdir(parents=True, exist_ok=True)
        summary_path.write_text(json.dumps(summary, indent=2) + "\n")
        tt = f"\n\n{fmt_tts(summary['time_to_solution'])}" if summary.get("time_to_solution") else ""
        print(f"\n{fmt_table(summary)}{tt}\n\nwrote {summary_path} "
              f"({summary['total_wall_s']:.0f} s)")
    if a.write_doc:
        summary = json.loads(summary_path.read_text())
        write_doc(summary, a.doc)
        print(f"wrote {a.doc} from {summary_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
