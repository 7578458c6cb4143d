"""Beyond one machine: what each MPI rank sends per step, measured, and a weak-scaling
estimate built on it (bench.py's summary key `weak_scaling`, a section of doc/performance.md).

Measured: the benchmark's large block (bench.py's LARGE) with the paper's settings and with
the forging examples' method (volume consistency, a neighbour build every 10 steps) on 1, 2
and 4 ranks, each for two run lengths; a preloaded MPI profiling shim
(bench/comm_count.c) counts the point-to-point bytes and messages each rank sends and its
MPI_Allreduce calls, and the difference between the two lengths is the traffic of the steps
alone (setup and the partner build cancel). LAMMPS's `Nghost` line gives the ghost atoms per
rank, so the traffic per ghost atom per step follows.

Estimated (a model, stated with its assumptions): a rank holding a cube of n particles in the
interior of a large decomposition has a ghost shell on all six sides as thick as the 2-rank
run measures (the lattice layers within LAMMPS's ghost cutoff: the pair cutoff cut_factor x
support radius, plus the neighbour skin); its step costs n x (the measured compute cost per
particle-step) plus the shell's traffic at an assumed per-rank bandwidth, an assumed latency
per message and per reduction level. The paper's settings give the block table, the forging
method's traffic the estimate for the forging cases at the paper's resolution.
"""
import datetime
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RANKS = (1, 2, 4)
STEPS = (20, 70)    # two run lengths; the per-step traffic is their difference / 50
# assumptions of the model (not measured here: the 2-core machine has no network)
BANDWIDTH = 1.0e9       # bytes/s per rank: a 25 GB/s node link shared by ~25 ranks
LATENCY = 2.0e-6        # s per message and per level of a reduction tree
PER_RANK = (5000, 20000, 100000)    # particles per rank in the estimate
MODEL_RANKS = (8, 64, 1000)
PAPER_PER_RANK = 10000  # particles per rank for the paper-resolution estimate
BEGIN = "<!-- BEGIN GENERATED weak-scaling (bench/scaling.py) -->"
END = "<!-- END GENERATED weak-scaling -->"


def hosts_env():
    """The variables tools/setup-hosts.sh wrote for the hosts (hosts.env in the cache)."""
    cache = Path(os.environ.get("TLSPH_CACHE", Path.home() / ".cache" / "tlsph"))
    return dict(l.split("=", 1) for l in (cache / "hosts.env").read_text().splitlines()
                if "=" in l and not l.startswith("#"))


def build_shim(out):
    """comm_count.so from bench/comm_count.c with the pypi host's MPI compiler wrapper."""
    env = hosts_env()
    mpicc = Path(env["PYPI_VENV"]) / "bin" / "mpicc"
    so = out / "comm_count.so"
    subprocess.run([str(mpicc), "-shared", "-fPIC", "-O2", str(ROOT / "bench" / "comm_count.c"),
                    "-o", str(so)], check=True)
    return so


def _run(text, ranks, rundir, plugin, shim):
    rundir.mkdir(parents=True, exist_ok=True)
    (rundir / "in.lmp").write_text(text)
    for f in rundir.glob("comm.*"):
        f.unlink()
    env = dict(os.environ, OMP_NUM_THREADS="1", TLSPH_BUILD_DIR=str(plugin),
               LD_PRELOAD=str(shim), TLSPH_COMM_OUT=str(rundir / "comm"))
    cmd = [str(ROOT / "tools" / "lmp"), "--host", "pypi", "-np", str(ranks), "-in", "in.lmp",
           "-log", "log.lammps", "-screen", "none"]
    p = subprocess.run(cmd, cwd=rundir, env=env, capture_output=True, text=True, timeout=1200)
    log = (rundir / "log.lammps").read_text() if (rundir / "log.lammps").exists() else ""
    if p.returncode != 0 or "Loop time" not in log:
        raise RuntimeError(f"scaling run in {rundir} failed:\n" + (p.stdout + p.stderr)[-2000:])
    counts = [list(map(int, (rundir / f"comm.{r}").read_text().split())) for r in range(ranks)]
    m = re.search(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms", log)
    g = re.search(r"^Nghost:\s+(\S+) ave", log, re.M)
    nb = re.search(r"Neighbor list builds = (\d+)", log)
    return dict(loop_s=float(m.group(1)), steps=int(m.group(2)), atoms=int(m.group(3)),
                nghost_avg=float(g.group(1)), neighbor_builds=int(nb.group(1)),
                counts=counts, command=f"cd {rundir} && LD_PRELOAD={shim} "
                f"TLSPH_COMM_OUT=comm " + " ".join(cmd))


def measure(out, plugin, scenes, cutghost, l0, face_area, forging_runs=None, compute_cost=None):
    """scenes: {name: input_for_steps}, input_for_steps(steps) -> LAMMPS input; the first
    scene's traffic enters the block model, the last one's the paper-resolution estimate.
    cutghost, l0 of the scenes (mm), face_area the area
    (mm^2) of the face the 2-rank decomposition cuts (its ghost count over that area is the
    shell's measured thickness, which the model uses); forging_runs:
    summary.json files of quick forging runs for the paper-resolution estimate;
    compute_cost: s per particle-step on 1 rank for the model (default: the first scene's
    1-rank run here, a single timing)."""
    out = Path(out) / "scaling"
    out.mkdir(parents=True, exist_ok=True)
    shim = build_shim(out)
    rows = []
    for k, (scene, input_for_steps) in enumerate(scenes.items()):
        for ranks in RANKS:
            a, b = (_run(input_for_steps(s), ranks, out / f"s{k}_np{ranks}_{s}", plugin, shim)
                      for s in STEPS)
            dn = b["steps"] - a["steps"]
            per = [[(y - x) / dn for x, y in zip(ca, cb)] for ca, cb in zip(a["counts"], b["counts"])]
            bytes_rank = sum(p[0] for p in per) / ranks
            rows.append(dict(
                scene=scene, ranks=ranks, particles=b["atoms"], nghost_per_rank=b["nghost_avg"],
                bytes_per_step_per_rank=bytes_rank,
                messages_per_step_per_rank=sum(p[1] for p in per) / ranks,
                allreduce_per_step=sum(p[2] for p in per) / ranks,
                bytes_per_ghost_per_step=bytes_rank / b["nghost_avg"] if b["nghost_avg"] else None,
                loop_s_per_step=(b["loop_s"] - a["loop_s"]) / dn,
                neighbor_builds=(a["neighbor_builds"], b["neighbor_builds"]),
                commands=[a["command"], b["command"]]))
    one = rows[0]
    comp = compute_cost or one["loop_s_per_step"] / one["particles"]    # s per particle-step
    names = list(scenes)

    def traffic(scene):
        """Per ghost bytes, interior-rank messages and reductions per step of a scene: an
        interior rank of a large decomposition exchanges with six neighbours what a rank
        of the 2-rank run (one shared face) exchanges with its one."""
        rs = [r for r in rows if r["scene"] == scene and r["ranks"] > 1]
        two = next(r for r in rs if r["ranks"] == 2)
        return dict(scene=scene, bytes_per_ghost=max(r["bytes_per_ghost_per_step"] for r in rs),
                    messages_interior=6 * two["messages_per_step_per_rank"],
                    allreduce=max(r["allreduce_per_step"] for r in rs),
                    nghost_2=two["nghost_per_rank"])
    block, forging = traffic(names[0]), traffic(names[-1])
    # the shell the lattice fills: whole layers within the cutoff (4 for 3.515 l0)
    shell = block["nghost_2"] * l0 ** 3 / face_area
    res = dict(date=datetime.datetime.now().isoformat(timespec="seconds"), rows=rows,
               cutghost_mm=cutghost, l0_mm=l0, shell_mm=shell, compute_s_per_particle_step=comp,
               compute_from="bench" if compute_cost else "here", block=block, forging=forging,
               bandwidth_bytes_per_s=BANDWIDTH, latency_s=LATENCY, steps=STEPS)
    model = []
    for n in PER_RANK:
        side = n ** (1 / 3) * l0
        ghosts = ((side + 2 * shell) ** 3 - side ** 3) / l0 ** 3
        t_comp = n * comp
        for P in MODEL_RANKS:
            t_comm = comm_time(ghosts, block, P)
            model.append(dict(per_rank=n, ranks=P, ghosts=ghosts, ghost_ratio=ghosts / n,
                              t_comp_s=t_comp, t_comm_s=t_comm,
                              efficiency=t_comp / (t_comp + t_comm)))
    res["model"] = model
    res["paper"] = paper_estimate(forging_runs or [], forging, shell / l0)
    return res


def comm_time(ghosts, t, ranks):
    """Seconds per step the model gives a rank with this many ghosts, traffic t (traffic())."""
    return (ghosts * t["bytes_per_ghost"] / BANDWIDTH + t["messages_interior"] * LATENCY
            + t["allreduce"] * LATENCY * math.log2(ranks))


def paper_estimate(summaries, traffic, shell):
    """The forging cases at the paper's l0 from their quick runs: particles x (l0 / l0_paper)^3,
    steps x (l0 / l0_paper) (the step follows l0 at the same press speed), the quick run's
    cost per particle-step (wall x ranks / particle-steps, the forging outputs and contacts
    included), ranks at PAPER_PER_RANK particles each and the hours at the model's efficiency
    (the ghost shell as thick in units of l0 as the benchmark's, shell)."""
    sys.path.insert(0, str(ROOT / "examples" / "forging"))
    import forging as fg    # the paper's l0 per case
    out = []
    for f in summaries:
        s = json.loads(Path(f).read_text())
        if s.get("stroke_pct", 0) < 99.9:
            continue
        lp = fg.TABLE4[s["case"]]["l0"]
        k = s["l0_mm"] / lp
        n, steps = s["particles"] * k ** 3, s["steps"] * k
        cost = s["wall_time_s"] * s["mpi_ranks"] / (s["particles"] * s["steps"])
        P = max(1, round(n / PAPER_PER_RANK))
        side = PAPER_PER_RANK ** (1 / 3)    # in units of l0; the shell scales with it
        ghosts = (side + 2 * shell) ** 3 - side ** 3
        t_comp = PAPER_PER_RANK * cost
        t_comm = comm_time(ghosts, traffic, P)
        eff = t_comp / (t_comp + t_comm)
        core_h = n * steps * cost / 3600
        out.append(dict(case=s["case"], title=s["title"], l0_quick=s["l0_mm"], l0_paper=lp,
                        particles_quick=s["particles"], steps_quick=s["steps"],
                        wall_quick_s=s["wall_time_s"], ranks_quick=s["mpi_ranks"],
                        cost_s_per_particle_step=cost, particles=n, steps=steps,
                        core_hours=core_h, ranks=P, efficiency=eff,
                        hours=core_h / (P * eff)))
    return out


def doc(w):
    """Markdown lines of the doc section."""
    L = [BEGIN, "## Beyond one machine: communication per step and a weak-scaling estimate\n"]
    scenes = list(dict.fromkeys(r["scene"] for r in w["rows"]))
    L.append(f"Generated from `summary.json` key `weak_scaling` (measured {w['date']}; "
             "bench/scaling.py; `bench.py --scaling-only --write-doc` reruns it and rewrites "
             "this section only). **Measured** on this machine: the large block "
             f"({w['rows'][0]['particles']} particles) with "
             + " and with ".join(scenes) + " on "
             + ", ".join(str(r) for r in RANKS) + " ranks (host pypi), each for "
             f"{w['steps'][0]} and {w['steps'][1]} steps; an MPI profiling shim preloaded into "
             "LAMMPS (bench/comm_count.c) counts the point-to-point bytes and messages each "
             "rank sends and its MPI_Allreduce calls, and the difference of the two runs is "
             "the traffic of the steps alone. Ghost atoms per rank are LAMMPS's `Nghost` "
             "average.\n")
    L.append("| settings | ranks | ghost atoms per rank | bytes sent per step per rank | "
             "messages per step per rank | MPI_Allreduce per step | bytes per ghost atom per "
             "step | neighbour builds (short / long run) |")
    L.append("|---|---:|---:|---:|---:|---:|---:|---|")
    for r in w["rows"]:
        bg = "" if r["bytes_per_ghost_per_step"] is None else f"{r['bytes_per_ghost_per_step']:.1f}"
        L.append(f"| {r['scene']} | {r['ranks']} | {r['nghost_per_rank']:.0f} | "
                 f"{r['bytes_per_step_per_rank']:.0f} | "
                 f"{r['messages_per_step_per_rank']:.1f} | {r['allreduce_per_step']:.2f} | {bg} | "
                 f"{r['neighbor_builds'][0]} / {r['neighbor_builds'][1]} |")
    L.append("")
    L.append("A ghost atom's position and velocity forward (6 doubles, `comm_modify vel "
             "yes`) and its force back (3 doubles) make 72 bytes per step; the volume "
             "consistency forwards its consistency factor every step (1 double more) and the "
             "ghosts' V0 and reference positions (4 doubles) after each neighbour build or "
             "reference reset, and a neighbour build moves the ghosts and migrating atoms "
             "anew. The model's compute cost is "
             f"{1e6 * w['compute_s_per_particle_step']:.3f} us per particle-step: "
             + ("the benchmark's large block with the paper's settings on 1 rank, measured "
                "with this section (`make bench`, the fastest of its repeats).\n"
                if w.get("compute_from") == "bench" else
                "the 1-rank run of this measurement (a single timing).\n"))
    L.append(f"**Estimated**: a rank in the interior of a large decomposition holding a cube of "
             f"n particles (lattice l0 {w['l0_mm']:g} mm) has a ghost shell on all six sides "
             f"{w['shell_mm']:.2f} mm thick: LAMMPS's ghost cutoff is {w['cutghost_mm']:.3f} mm (the "
             "pair cutoff, cut_factor 1.5 x support radius 2.01 l0, plus the skin 0.5 mm), and "
             "the 2-rank run's ghosts over the face it cuts measure the whole lattice layers "
             "within it; "
             f"{w['block']['messages_interior']:.0f} messages per step (the measured count per "
             "shared face, times six), the measured reductions, and with the paper's settings "
             f"{w['block']['bytes_per_ghost']:.1f} bytes per ghost atom per step (the block's "
             "compute cost above); the model assumes "
             f"{w['bandwidth_bytes_per_s'] / 1e9:g} GB/s per rank (a 25 GB/s node link shared by "
             f"about 25 ranks), {1e6 * w['latency_s']:g} us per message and per level of a "
             "reduction tree, and no overlap of communication with computation. Efficiency = "
             "compute / (compute + communication) per step:\n")
    L.append("| particles per rank | ghost atoms per rank (/ n) | compute per step (ms) | "
             + " | ".join(f"{P} ranks: comm (ms), efficiency" for P in MODEL_RANKS) + " |")
    L.append("|---:|---:|---:|" + "---:|" * len(MODEL_RANKS))
    for n in PER_RANK:
        ms = [m for m in w["model"] if m["per_rank"] == n]
        L.append(f"| {n} | {ms[0]['ghosts']:.0f} ({ms[0]['ghost_ratio']:.2f}) | "
                 f"{1e3 * ms[0]['t_comp_s']:.2f} | "
                 + " | ".join(f"{1e3 * m['t_comm_s']:.3f}, {100 * m['efficiency']:.0f} %" for m in ms)
                 + " |")
    L.append("")
    big = [m for m in w["model"] if m["ranks"] == MODEL_RANKS[-1]]
    ok = [m["per_rank"] for m in big if m["efficiency"] >= 0.9]
    L.append(f"The ghost shell is {w['shell_mm'] / w['l0_mm']:.2f} l0 thick, so a small rank "
             f"holds more ghosts than particles ({big[0]['ghost_ratio']:.1f} per particle at "
             f"{big[0]['per_rank']}). The traffic per rank does not grow with the rank count, "
             "the reductions only by log2 P: "
             + (f"at {MODEL_RANKS[-1]} ranks the estimate is at or above 90 % from {min(ok)} "
                "particles per rank." if ok else
                f"at {MODEL_RANKS[-1]} ranks no rank size of the table reaches 90 %.") + "\n")
    if w.get("paper"):
        L.append("The forging cases at the paper's resolution, from this machine's quick runs "
                 "(`run_case.py CASE --res quick`, the whole stroke): particles x (l0 quick / l0 "
                 "paper)^3, steps x (l0 quick / l0 paper), the quick run's cost per "
                 "particle-step (wall time x ranks over particle-steps: contacts, resets and "
                 f"output included), {PAPER_PER_RANK} particles per rank, and the model's "
                 "efficiency for that rank size with the traffic of the forging method, "
                 f"{w['forging']['bytes_per_ghost']:.1f} bytes per ghost atom and "
                 f"{w['forging']['messages_interior']:.0f} messages per step:\n")
        L.append("| case | quick: l0, particles, steps, wall s x ranks | paper l0 (mm) | "
                 "particles | steps | core-hours | ranks | efficiency | hours |")
        L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for p in w["paper"]:
            L.append(f"| {p['title']} | {p['l0_quick']:g}, {p['particles_quick']}, "
                     f"{p['steps_quick']}, {p['wall_quick_s']:.0f} x {p['ranks_quick']} | "
                     f"{p['l0_paper']:g} | {p['particles']:.3g} | {p['steps']:.3g} | "
                     f"{p['core_hours']:.0f} | {p['ranks']} | {100 * p['efficiency']:.0f} % | "
                     f"{p['hours']:.2f} |")
        L.append("")
        L.append("These are estimates: the cost per particle-step at the paper's l0 is taken "
                 "from the quick run (the share of particles in contact and the reset rate "
                 "change with resolution), the step count from l0 alone, and a forging "
                 "decomposition is not a set of equal cubes (the billet fills part of the "
                 "box and moves; LAMMPS's `balance` and `fix balance` even out the particle "
                 "counts).\n")
    L.append("Commands (the shim is built by bench/scaling.py from bench/comm_count.c):\n")
    L.append("```")
    for r in w["rows"]:
        for c in r["commands"]:
            L.append(c.replace(str(ROOT), "$REPO"))
    L.append("```\n")
    L.append(END)
    return L


def write_section(w, path):
    """Replace the generated section in the doc at path (appended where there is none)."""
    text = Path(path).read_text()
    block = "\n".join(doc(w)) + "\n"
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + block + text[text.index(END) + len(END) + 1:]
    else:
        text = text.rstrip("\n") + "\n\n" + block
    Path(path).write_text(text)
