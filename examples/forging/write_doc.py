#!/usr/bin/env python3
"""Write the generated parts of doc/forging.md from the runs' summary.json files:
the quick-run table (between the GENERATED markers) and the pictures list.

  write_doc.py [--runs build/forging] [--res quick]

Run after `run_case.py CASE --res quick` and `render.py CASE` for the cases to list; a
case without a summary is listed as not run. Do not edit the numbers by hand.
"""
import argparse
import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import forging as fg  # noqa: E402

DOC = fg.ROOT / "doc" / "forging.md"
CASES = ["pipe", "yoke", "fourarm", "crank"]
BEGIN, END = "<!-- BEGIN GENERATED quick-runs (examples/forging/write_doc.py) -->", \
    "<!-- END GENERATED quick-runs -->"


def motion(s):
    """The press motion of a run in words: speed and ramp, or slow stage, speed, ramps."""
    m = s.get("press_motion") or {"vmax": s.get("press_speed", 0), "ramp": s.get("press_ramp_mm") or 0}
    if "v1" in m and m["v1"] != m["vmax"]:
        return (f"{m['v1']:g} m/s after {m['ramp']:g} mm, to {m['s1']:g} mm; "
                f"{m['vmax']:g} m/s after {m['ramp2']:g} mm more")
    return f"{m['vmax']:g} m/s after {m['ramp']:g} mm"


def quiet(s):
    """KE/IE without the rows of a numerical blow-up, where it differs."""
    q = s.get("ke_ie_max_after_contact_without_blowups")
    if q is None or abs(q - s.get("ke_ie_max_after_contact", q)) < 1e-12:
        return ""
    return f"; {100 * q:.2f} % without blow-up rows"


def vfill(s):
    """The volumetric fill of the closed impression and its volume, where the case has one."""
    f = s.get("fill")
    return "" if not f else f"{f['volumetric_fill']:.3f} of {f['cavity_mm3']:.0f} mm^3"


def particles(s):
    """The whole part's particles, and the model's where it is cut on symmetry planes."""
    sym = s.get("symmetry", "full")
    if sym in (None, "full"):
        return str(s["particles"])
    return f"{s['particles']} ({sym}: {s['modelled_particles']})"


def table(runs, res):
    rows = ["| case | l0 (mm) | particles | steps | stroke done | peak force (kN) | resets | "
            "die fill | volumetric fill | flash | max plastic strain | max abs(det F - 1) | press motion (uniform accelerations) | "
            "max KE/IE from 5 % after contact | self-contact events | wall time (s), ranks, host | method |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---|---|"]
    stab = ["| case | NaN/Inf | particles lost (start -> end) | det F <= 0 at end | min det F at end | "
            "max die overlap / l0 (step max over run) | max particle speed (bound) | "
            "die work W (J) | billet E: KE+elastic+plastic+viscous+hourglass (J) | "
            "contacts E_c (J) | balance error (W-E-E_c)/W | share to the contacts (W-E)/W | "
            "first blow-up (speed > bound) at | balance error just before it | "
            "steps the damping limit set |",
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    cmds = []
    for c in CASES:
        f = runs / f"{c}-{res}" / "summary.json"
        if not f.exists():
            rows.append(f"| {c} | not run | | | | | | | | | | | | | | |")
            continue
        s = json.loads(f.read_text())
        fold = "" if s.get("fold_events") is None else str(s["fold_events"])
        rows.append(
            f"| {s['title']} | {s['l0_mm']} | {particles(s)} | {s['steps']} | "
            f"{s['stroke_pct']:.0f} % ({s['stroke_mm']:.2f} mm) | {s['peak_force_kN']:.1f} | "
            f"{s['resets']} | {s['die_fill_fraction']:.3f} | {vfill(s)} | {s['flash_fraction']:.3f} | "
            f"{s['max_plastic_strain']:.2f} | {s['max_abs_detF_minus_1']:.3f} | "
            f"{motion(s)} | "
            f"{100 * s.get('ke_ie_max_after_contact', s['ke_ie_max_after_5pct']):.2f} % "
            f"(at {s.get('ke_ie_max_after_contact_at_mm', float('nan')):.2f} mm){quiet(s)} | {fold} | "
            f"{s['wall_time_s']:.0f}, {s['mpi_ranks']}, {s['host']} | {s.get('method', 'paper')} |")
        st = s.get("stability")
        if st:
            fmt = lambda v, f: "n/a" if v is None else format(v, f)
            pct = lambda v, f: "n/a" if v is None else format(100 * v, f) + " %"
            stab.append(
                f"| {c} | {'yes' if st['nan_or_inf'] else 'no'} | {st['particles_lost']} "
                f"({st['particles_start']} -> {st['particles_end']}) | {st['detF_nonpositive_end']} | "
                f"{st['min_detF_end']:.3f} | {fmt(st['max_overlap_over_l0'], '.3f')} | "
                f"{fmt(st['max_particle_speed'], '.1f')} ({st['speed_bound']:g}) m/s | "
                f"{fmt(st['work_dies_J'], '.1f')} | {fmt(st['energy_sum_J'], '.1f')} | "
                f"{fmt(st.get('contact_energy_J'), '.1f')} | "
                f"{pct(st['energy_balance_rel_error'], '.2f') if st.get('contact_energy_J') is not None else 'n/a'} | "
                f"{pct(st.get('energy_balance_rel_error_without_contact', st['energy_balance_rel_error']), '.1f')} | "
                f"{'none' if st.get('first_speed_blowup_at_mm') is None else format(st['first_speed_blowup_at_mm'], '.2f') + ' mm'} | "
                f"{'' if st.get('energy_balance_rel_error_before_first_blowup') is None else format(100 * st['energy_balance_rel_error_before_first_blowup'], '.1f') + ' %'} | "
                f"{pct(st.get('damping_limited_steps'), '.1f')} |")
        else:
            stab.append(f"| {c} | not measured (older run) | | | | | | | | | | | | | |")
        cmds.append(f"# {c}: " + s["command"].replace(str(fg.ROOT), "$REPO"))
    pics = []
    img = fg.ROOT / "doc" / "img" / "forging"
    for c in CASES:
        for kind, what in (("force_stroke", "force vs displacement"),
                           ("von_mises", "section, von Mises stress"),
                           ("plastic_strain", "section, equivalent plastic strain")):
            p = img / f"{c}_{kind}.png"
            if p.exists():
                pics.append(f"![{c}: {what}](img/forging/{p.name})")
    return ("\n".join(rows) + "\n\nStability, from the same runs:\n\n"
            + "\n".join(stab) + "\n\nThe commands that produced them (`run_case.py` runs them; "
            "`$REPO` is the repository root, wall time includes LAMMPS start-up, the "
            "partner build and output):\n\n```\n" + "\n".join(cmds) + "\n```\n\n"
            + "\n\n".join(pics) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=Path, default=fg.ROOT / "build" / "forging")
    ap.add_argument("--res", default="quick")
    a = ap.parse_args(argv)
    text = DOC.read_text()
    new = BEGIN + "\n" + table(a.runs, a.res) + END
    text = re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda m: new, text, flags=re.S)
    DOC.write_text(text)
    print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
