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


def table(runs, res):
    rows = ["| case | l0 (mm) | particles | steps | stroke done | peak force (kN) | resets | "
            "die fill | flash | max plastic strain | max abs(det F - 1) | max KE/IE after 5 % | "
            "self-contact events | wall time (s), ranks, host |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    cmds = []
    for c in CASES:
        f = runs / f"{c}-{res}" / "summary.json"
        if not f.exists():
            rows.append(f"| {c} | not run | | | | | | | | | | | | |")
            continue
        s = json.loads(f.read_text())
        fold = "" if s.get("fold_events") is None else str(s["fold_events"])
        rows.append(
            f"| {s['title']} | {s['l0_mm']} | {s['particles']} | {s['steps']} | "
            f"{s['stroke_pct']:.0f} % ({s['stroke_mm']:.2f} mm) | {s['peak_force_kN']:.1f} | "
            f"{s['resets']} | {s['die_fill_fraction']:.3f} | {s['flash_fraction']:.3f} | "
            f"{s['max_plastic_strain']:.2f} | {s['max_abs_detF_minus_1']:.3f} | "
            f"{100 * s['ke_ie_max_after_5pct']:.2f} % | {fold} | "
            f"{s['wall_time_s']:.0f}, {s['mpi_ranks']}, {s['host']} |")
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
    return ("\n".join(rows) + "\n\nThe commands that produced them (`run_case.py` runs them; "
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
