#!/usr/bin/env python3
"""Run one forging case end to end: dies -> LAMMPS -> force-stroke CSV, plot, summary.

  run_case.py CASE [--res quick|paper|test] [--method paper|switch|lowdiss|consistent|surface] [--host pypi|debian]
              [-np N] [--out DIR]
              [--stop PCT] [--nframes N] [--post-only]
  run_case.py --write-doc        # regenerate the numbers table of doc/forging.md

CASE is a folder of examples/forging (pipe, yoke, fourarm, crank) holding case.py (die
geometry, dimensions, parameters) and in.CASE (the LAMMPS input). Output, by default in
build/forging/CASE-RES/: the die STLs, CASE.dump (OVITO), DIE.STEP.vtp (die maps),
force_stroke.csv, force_stroke.png, summary.json, log.lammps.
Use the venv Python of the pypi host (it has trimesh, manifold3d, matplotlib, ovito).
"""
import argparse
import importlib.util
import json
import os
import shlex
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import forging as fg  # noqa: E402

ROOT = fg.ROOT
CASES = ["pipe", "yoke", "fourarm", "crank"]


def load_case(name):
    spec = importlib.util.spec_from_file_location(f"case_{name}", HERE / name / "case.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def default_method(case):
    """surface, or the case's DEFAULT_METHOD where surface does not yet meet its bounds"""
    return getattr(case, "DEFAULT_METHOD", "surface")


def lammps_command(case, l0, out, host, nranks, stop, nframes, method, over=None):
    cmd = [str(ROOT / "tools" / "lmp"), "--host", host, "-np", str(nranks),
           "-in", str(HERE / case.NAME / f"in.{case.NAME}"), "-log", str(out / "log.lammps"),
           "-var", "out", str(out), "-var", "fdir", str(HERE), "-var", "stop", str(stop),
           "-var", "nframes", str(nframes), "-var", "method", method]
    # LAMMPS keeps the first -var of a name, so an override replaces the case's value
    for k, v in {**case.vars_for(l0), **(over or {})}.items():
        cmd += ["-var", k, f"{v:.10g}" if isinstance(v, float) else str(v)]
    return cmd


def run(case, res, host, nranks, out, stop=100.0, nframes=20, quiet=False, method=None,
        over=None):
    method = method or default_method(case)
    l0 = case.RES[res]
    out.mkdir(parents=True, exist_ok=True)
    for old in list(out.glob("*.vtp")) + list(out.glob("*.dump")) + [out / "force_stroke.csv"]:
        old.unlink(missing_ok=True)
    t0 = time.time()
    case.make_dies(out, l0)
    t_dies = time.time() - t0
    cmd = lammps_command(case, l0, out, host, nranks, stop, nframes, method, over)
    t0 = time.time()
    with subprocess.Popen(cmd, cwd=out, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, bufsize=1) as p:
        tail = []
        for line in p.stdout:
            tail = (tail + [line])[-60:]
            if not quiet and (line.startswith(("Step", "ERROR", "WARNING", "FORGING"))
                              or line[:12].strip().isdigit()):
                print(line, end="", flush=True)
        rc = p.wait()
    wall = time.time() - t0
    if rc != 0:
        sys.stderr.write("".join(tail))
        raise SystemExit(f"LAMMPS failed (rc {rc}) for {case.NAME} {res}; log in {out}/log.lammps")
    info = dict(case=case.NAME, res=res, l0=l0, method=method, host=host, mpi_ranks=nranks,
                stop_pct=stop, overrides=over or {},
                wall_time_s=round(wall, 2), die_generation_s=round(t_dies, 2),
                command=" ".join(shlex.quote(c) for c in cmd))
    (out / "run.json").write_text(json.dumps(info, indent=2) + "\n")
    return info


def log_facts(out):
    """Particles, steps, loop time and the CPU-use line from log.lammps."""
    facts = dict(particles=None, steps=0, loop_time_s=0.0)
    for line in (out / "log.lammps").read_text().splitlines():
        if line.startswith("Created") and line.rstrip().endswith("atoms"):
            facts["particles"] = int(line.split()[1])
        if line.startswith("Loop time of"):
            w = line.split()
            facts["loop_time_s"] += float(w[3])
            facts["steps"] += int(w[8])
    facts["loop_time_s"] = round(facts["loop_time_s"], 2)
    return facts


def plot(case, d, out, res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for label, col in getattr(case, "PLOT", {"press (punch) force": "force_kN"}).items():
        ax.plot(d["stroke_mm"], d[col], lw=1.4, label=label)
    ax.set_xlabel(getattr(case, "XLABEL", "punch displacement (mm)"))
    ax.set_ylabel("force (kN)")
    ax.set_title(f"{case.TITLE}: force vs displacement ({res}, l0 {case.RES[res]} mm)",
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "force_stroke.png", dpi=120)
    plt.close(fig)


SPEED_BOUND = 5.0      # a particle faster than 5 x the fastest die is flagged (stability)


def ke_ie_after_contact(d, stroke, speed_bound=None):
    """The quasi-static measure: max KE/IE over the rows from 5 % of the stroke after the
    press first meets the billet (first row with a non-zero press force) to the end.
    Returns (stroke at first contact, max KE/IE, stroke where it peaks). With speed_bound,
    the rows where a particle is faster than the bound (a numerical blow-up, not the
    press's doing) are left out."""
    s, f = d["stroke_mm"], d["force_kN"]
    hit = np.nonzero(np.abs(f) > 1e-9)[0]
    s0 = float(s[hit[0]]) if len(hit) else 0.0
    sel = s >= s0 + 0.05 * stroke
    if speed_bound is not None and "max_speed" in d:
        sel &= d["max_speed"] <= speed_bound
    if not sel.any():
        sel = np.ones(len(s), bool)
    k = np.nonzero(sel)[0][np.argmax(d["ke_ie"][sel])]
    return round(s0, 4), float(d["ke_ie"][k]), round(float(s[k]), 4)


def stability(case, out, l0, d, frames, facts):
    """The stability numbers from the run's outputs: NaN/Inf anywhere (dump frames,
    force-stroke rows, thermo), particles lost, det F <= 0 at the end, the largest die
    overlap over every step (fix vector of f_DIE[13], printed by run_stroke.lmp; the die
    maps' MaxPenetration as a cross-check) over l0, the largest particle speed over every
    step against SPEED_BOUND x the die speed, and the energy balance: the dies' work on
    the billet (sum of f_DIE[10]) against compute tlsph/energy's sum (kinetic + elastic +
    plastic + viscous + hourglass) plus the energy the die and self contacts took up
    (f_DIE[14], f_folds[5]: stored penalty energy, contact damping, friction)."""
    log = (out / "log.lammps").read_text()
    st = {}
    for line in log.splitlines():
        if line.startswith("FORGING STABILITY"):
            w = line.split()[2:]
            st = {w[i]: float(w[i + 1]) for i in range(0, len(w) - 1, 2)}
    nonfinite_dump = any(not np.isfinite(fr[c]).all() for _, fr in frames for c in fr)
    nonfinite_csv = any(not np.isfinite(v).all() for v in d.values())
    low = log.lower()
    nonfinite_log = any(w in low.split() for w in ("nan", "-nan", "inf", "-inf"))
    _, last = frames[-1]
    counts = [len(fr["id"]) for _, fr in frames]
    created = facts["particles"] or counts[0]
    J = last["detF"]
    vmax = case.vars_for(l0)["vmax"]
    vtp_pen = []
    for die in case.DIES:
        f = fg.last_vtp(out, die)
        if f:
            cells = fg.read_vtp(f)[2]
            if "MaxPenetration" in cells:
                vtp_pen.append(float(np.max(cells["MaxPenetration"])))
    pen = st.get("overlap_max_mm")
    work, esum, econ = st.get("work_J"), st.get("energy_sum_J"), st.get("contact_J")
    if work is None and "work_J" in d:
        work, esum = float(d["work_J"][-1]), float(d["energy_sum_J"][-1])
        econ = float(d["contact_J"][-1]) if "contact_J" in d else None
    # the first force-stroke row with a particle above the speed bound (a blow-up) and the
    # energy balance on the row before it
    first_blowup_mm, err_before = None, None
    if "max_speed" in d:
        fast = np.nonzero(d["max_speed"] > SPEED_BOUND * vmax)[0]
        if len(fast):
            first_blowup_mm = round(float(d["stroke_mm"][fast[0]]), 4)
            k = fast[0] - 1
            if k >= 0 and d["work_J"][k] > 0:
                c = d["contact_J"][k] if "contact_J" in d else 0.0
                err_before = round(float((d["work_J"][k] - c - d["energy_sum_J"][k]) / d["work_J"][k]), 4)
    # the balance on every force-stroke row once the dies have done 1 % of their final work
    bal_rows = None
    if "contact_J" in d and work:
        w = d["work_J"]
        rows = w > 0.01 * work
        if rows.any():
            bal = (w - d["contact_J"] - d["energy_sum_J"])[rows] / w[rows]
            bal_rows = round(float(bal[np.argmax(np.abs(bal))]), 5)
    s = dict(
        nan_or_inf=bool(nonfinite_dump or nonfinite_csv or nonfinite_log),
        particles_start=int(created), particles_end=int(counts[-1]),
        particles_lost=int(created - counts[-1]), particles_min_over_frames=int(min(counts)),
        detF_nonpositive_end=int(np.sum(J <= 0)), min_detF_end=float(np.min(J)),
        max_detF_end=float(np.max(J)),
        min_detF_over_rows=float(np.min(d["min_detF"])) if "min_detF" in d else None,
        max_overlap_mm=pen, max_overlap_over_l0=(round(pen / l0, 4) if pen is not None else None),
        max_overlap_vtp_mm=(max(vtp_pen) if vtp_pen else None),
        contact_radius_over_l0=0.5 * case.PARAMS["Hp"],
        max_particle_speed=st.get("speed_max"), speed_bound=SPEED_BOUND * vmax,
        speed_ok=(st["speed_max"] <= SPEED_BOUND * vmax) if "speed_max" in st else None,
        resets=int(d["resets"][-1]),
        # share of the steps whose length the damping forces' limit set (not the CFL limit)
        damping_limited_steps=st.get("damping_limited"),
        work_dies_J=work, energy_sum_J=esum, contact_energy_J=econ,
        energy_terms_J={k: st.get(f"{k}_J") for k in
                        ("kinetic", "elastic", "plastic", "viscous", "hourglass", "contact",
                         "friction")},
        energy_balance_rel_error=(round((work - (econ or 0.0) - esum) / work, 5) if work else None),
        energy_balance_rel_error_without_contact=(round((work - esum) / work, 4) if work else None),
        energy_balance_worst_row=bal_rows,
        first_speed_blowup_at_mm=first_blowup_mm,
        energy_balance_rel_error_before_first_blowup=err_before,
    )
    return s


def postprocess(case, out, res):
    info = json.loads((out / "run.json").read_text())
    l0 = case.RES[res]
    d = fg.read_csv(out / "force_stroke.csv")
    plot(case, d, out, res)
    frames = fg.read_dump_frames(out / f"{case.NAME}.dump")
    # a model cut on symmetry planes: its frames unfolded to the whole part, whose
    # numbers (force and energies are the whole part's in the outputs already) follow
    planes = fg.symmetry_planes((out / "log.lammps").read_text())
    copies = 2 ** len(planes)
    model = frames[-1][1]
    frames = [(s, fg.unfold(fr, planes)) for s, fr in frames]
    step, last = frames[-1]
    pos = np.c_[last["x"], last["y"], last["z"]]
    n = len(pos)
    flash = case.flash_fraction(pos, l0)
    fill = {}
    for die in case.FILL_DIES:
        f = fg.last_vtp(out, die)
        fill[die] = fg.vtp_fill(f, lambda c, die=die: case.cavity_faces(die, c) &
                                fg.on_model_side(c, planes, model)) if f else None
    pct = 100 * d["stroke_mm"] / case.vars_for(l0)["stroke"]
    late = pct >= 5
    keie = d["ke_ie"][late] if late.any() else d["ke_ie"]
    facts = log_facts(out)
    if facts["particles"]:
        facts["particles"] *= copies
    done = {}
    for line in (out / "log.lammps").read_text().splitlines():
        if line.startswith("FORGING DONE"):
            w = line.split()
            done = dict(step=int(w[5]), stroke=float(w[7]), pct=float(w[13]))
    finite = all(np.isfinite(last[c]).all() for c in last)
    stab = stability(case, out, l0, d, frames, facts)
    cstart, keie_c, keie_c_at = ke_ie_after_contact(d, case.vars_for(l0)["stroke"])
    _, keie_q, keie_q_at = ke_ie_after_contact(d, case.vars_for(l0)["stroke"],
                                               SPEED_BOUND * case.vars_for(l0)["vmax"])
    summary = dict(
        case=case.NAME, title=case.TITLE, res=res, l0_mm=l0,
        particles=n, particles_created=facts["particles"], lost_particles=(facts["particles"] or n) - n,
        billet_volume_mm3=round(n * l0 ** 3, 1),
        part_volume_mm3=round(float(case.part_volume(l0)), 1) if hasattr(case, "part_volume") else None,
        steps=done.get("step", int(d["step"][-1])), frames=len(frames),
        stroke_mm=done.get("stroke", float(d["stroke_mm"][-1])),
        stroke_pct=done.get("pct", float(pct[-1])),
        peak_force_kN=float(np.max(np.abs(d["force_kN"]))),
        final_force_kN=float(d["force_kN"][-1]),
        resets=int(d["resets"][-1]),
        fold_events=int(d["fold_events"][-1]) if "fold_events" in d else None,
        die_fill={k: (round(v, 4) if v is not None else None) for k, v in fill.items()},
        die_fill_fraction=(round(float(np.mean([v for v in fill.values() if v is not None])), 4)
                           if fill else None),
        flash_fraction=round(flash, 4),
        max_plastic_strain=float(np.max(last["plastic_strain"])),
        max_abs_detF_minus_1=float(np.max(np.abs(last["detF"] - 1))),
        ke_ie_max_after_5pct=float(np.max(keie)), ke_ie_final=float(d["ke_ie"][-1]),
        contact_start_mm=cstart, ke_ie_max_after_contact=keie_c,
        ke_ie_max_after_contact_at_mm=keie_c_at,
        ke_ie_max_after_contact_without_blowups=keie_q,
        ke_ie_max_after_contact_without_blowups_at_mm=keie_q_at,
        press_speed=case.vars_for(l0)["vmax"], press_ramp_mm=case.vars_for(l0).get("ramp"),
        press_motion={k: case.vars_for(l0)[k] for k in ("vmax", "ramp", "v1", "s1", "ramp2")
                      if k in case.vars_for(l0)},
        volume_consistency=(fg.volume_consistency(last, l0, case.PARAMS["skr"])
                            if "density_ratio" in last else None),
        # the closed impression's share that the billet fills (SPH volume fraction >= 1/2)
        fill=(fg.volumetric_fill(pos, l0 ** 3 * last["detF"], case.PARAMS["skr"] * l0,
                                 case.impression(l0), 0.25 * l0) if hasattr(case, "impression") else None),
        shape=(case.shape_check(last, l0, done.get("stroke", float(d["stroke_mm"][-1])))
               if hasattr(case, "shape_check") else None),
        die_loads=(case.die_loads(out, last, l0, done.get("stroke", float(d["stroke_mm"][-1])),
                                  copies=copies)
                   if hasattr(case, "die_loads") else None),
        against_theory=case.against_theory(d, l0) if hasattr(case, "against_theory") else None,
        dissipation_share=(round(float((d["viscous_J"][-1] + d["hourglass_J"][-1])
                                       / d["work_J"][-1]), 4) if d["work_J"][-1] > 0 else None),
        kinetic_J_final=float(d["kinetic_J"][-1]), internal_J_final=float(d["internal_J"][-1]),
        finite=bool(finite),
        stability=stab,
        wall_time_s=info["wall_time_s"], loop_time_s=facts["loop_time_s"],
        die_generation_s=info["die_generation_s"],
        method=info.get("method", "paper"), host=info["host"], mpi_ranks=info["mpi_ranks"],
        symmetry=fg.MODELS[copies], copies=copies, modelled_particles=len(model["x"]),
        command=info["command"],
        outputs=sorted(p.name for p in out.iterdir() if p.is_file() and not p.name.endswith(".vtp"))
        + [f"{len(list(out.glob('*.vtp')))} die maps *.STEP.vtp"],
    )
    fg.write_json(out / "summary.json", summary)
    return summary


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", nargs="?", choices=CASES)
    ap.add_argument("--res", default="quick", choices=["quick", "paper", "test"])
    ap.add_argument("--host", default=os.environ.get("TLSPH_HOST", "pypi"), choices=["pypi", "debian"])
    ap.add_argument("-np", type=int, default=2, dest="nranks")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--stop", type=float, default=100.0, help="stop at this percent of the stroke")
    ap.add_argument("--nframes", type=int, default=20, help="dump frames over the whole stroke")
    ap.add_argument("--post-only", action="store_true", help="only redo plot and summary")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--method", choices=["paper", "switch", "lowdiss", "consistent", "surface"],
                    help="method settings (examples/forging/method.lmp); default surface, "
                         "switch for the crank")
    ap.add_argument("--var", action="append", default=[], metavar="NAME=VALUE",
                    help="set an input variable of the case (e.g. up_paper=0.3), repeatable")
    ap.add_argument("--write-doc", action="store_true",
                    help="write the quick-run table of doc/forging.md from the summaries")
    a = ap.parse_args(argv)
    if a.write_doc:
        import write_doc
        write_doc.main([])
        return
    if not a.case:
        ap.error("CASE required")
    case = load_case(a.case)
    over = {}
    for kv in a.var:
        k, sep, v = kv.partition("=")
        if not sep or not k:
            ap.error(f"--var expects NAME=VALUE, got '{kv}'")
        over[k] = v
    out = (a.out or ROOT / "build" / "forging" / f"{a.case}-{a.res}").resolve()
    if not a.post_only:
        run(case, a.res, a.host, a.nranks, out, a.stop, a.nframes, a.quiet, a.method, over)
    s = postprocess(case, out, a.res)
    keys = ["particles", "steps", "stroke_pct", "peak_force_kN", "resets", "die_fill_fraction",
            "flash_fraction", "max_plastic_strain", "max_abs_detF_minus_1",
            "ke_ie_max_after_contact", "wall_time_s"]
    print(f"\n{case.TITLE} ({a.res}): " + ", ".join(f"{k} {s[k]}" for k in keys))
    print("stability: " + ", ".join(f"{k} {v}" for k, v in s["stability"].items()))
    print(f"output in {out}: {case.NAME}.dump, *.vtp, force_stroke.csv, force_stroke.png, summary.json")


if __name__ == "__main__":
    main()
