#!/usr/bin/env python3
"""Writes the numbers of build/stability/summary.json and bad_input.json into
doc/stability.md, between the markers <!-- summary:begin --> and <!-- summary:end -->.
Usage: tools/stability_doc.py [build/stability] (make stability runs it)."""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
src = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "stability"
doc = ROOT / "doc" / "stability.md"


def fmt(v, f="{:.3g}"):
    return "-" if v is None else f.format(v)


lines = []
summary = src / "summary.json"
if summary.exists():
    data = json.loads(summary.read_text())
    lines += ["| case | host | mode | ranks | steps | atoms | NaN/Inf | lost | det F <= 0 | max pen. / l0 |"
              " v max (bound) | max hg error | energy mismatch | closed | other |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for key in sorted(data):
        r = data[key]
        e = r["energy"]
        other = []
        if "angmom_drift" in r:
            other.append(f"L drift {r['angmom_drift']:.2g}")
        if "resets" in r:
            other.append(f"{r['resets']} resets (last step {r['last_reset_step']})")
            p = r.get("resets_per_particle")
            if p:
                other.append(f"per particle min {p['min']} / max {p['max']} / mean {p['mean']:.2f}"
                             + (f", most at {p['most_at']}" if p["most_at"] else ""))
        if "largest_gap_l0" in r:
            other.append(f"separated, gap {r['largest_gap_l0']:.2f} l0")
        lines.append(
            f"| {key.split('.')[0]} | {r.get('host', '-')} | {r['mode']} | {r['ranks']} | {r['steps']} | {r['atoms']} | "
            f"{'no' if r['finite'] else 'YES'} | {r['lost']} | {r['detF_particles']} | "
            f"{fmt(r.get('max_penetration_l0'))} | {r['vmax']:.4g} ({r['vbound']:g}) | "
            f"{fmt(r.get('hgerror_max'))} | "
            f"{100 * e['mismatch']:+.2f} % | {'yes' if e['closed'] else 'no'} | {'; '.join(other)} |")
    lines.append("")
    lines.append("Energy terms at the end (J): ")
    lines.append("")
    lines.append("| case | host | mode | ranks | external work | kinetic | elastic | plastic | viscous | hourglass | fracture |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|")
    for key in sorted(data):
        r, e = data[key], data[key]["energy"]
        lines.append(f"| {key.split('.')[0]} | {r.get('host', '-')} | {r['mode']} | {r['ranks']} | {e['external_work']:.4g} | "
                     f"{e['kinetic']:.4g} | {e['elastic']:.4g} | {e['plastic']:.4g} | "
                     f"{e['viscous']:.4g} | {e['hourglass']:.4g} | {fmt(e.get('fracture'), '{:.4g}')} |")
bad = sorted(src.glob("bad_input.*.json"))
for b in bad:
    r = json.loads(b.read_text())
    lines.append("")
    lines.append(f"Bad-input catalogue on host {r['host']}: {r['passed']} of {r['size']} cases pass "
                 f"({r['styles']} styles; {r['number_cases']} malformed-number cases, each naming "
                 f"the style and keyword in its ERROR line; test_errors.py adds "
                 f"{r['also_in_test_errors']} more){'; failed: ' + ', '.join(r['failed']) if r['failed'] else ''}.")
text = doc.read_text()
begin, end = "<!-- summary:begin -->", "<!-- summary:end -->"
head, _, rest = text.partition(begin)
_, _, tail = rest.partition(end)
doc.write_text(head + begin + "\n" + "\n".join(lines) + "\n" + end + tail)
print(f"wrote {doc}")
