#!/usr/bin/env python3
"""Writes the numbers of build/stability/summary.json, the four forging cases'
build/forging/CASE-quick/summary.json and bad_input.*.json into doc/stability.md, each
between its markers (<!-- summary:begin --> ... <!-- summary:end -->, forging, badinput);
a block whose runs are not in this build is kept as it is.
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
              " v max (bound) | max hg error | energy mismatch | other |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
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
        if "length_mm" in r:
            (l0, l1), (f0, f1) = r["length_mm"], r["foot_radius_mm"]
            other.append(f"length {l0:.2f} -> {l1:.2f} mm, foot radius {f0:.2f} -> {f1:.2f} mm")
        if "largest_gap_l0" in r:
            other.append(f"separated, gap {r['largest_gap_l0']:.2f} l0")
        lines.append(
            f"| {key.split('.')[0]} | {r.get('host', '-')} | {r['mode']} | {r['ranks']} | {r['steps']} | {r['atoms']} | "
            f"{'no' if r['finite'] else 'YES'} | {r['lost']} | {r['detF_particles']} | "
            f"{fmt(r.get('max_penetration_l0'))} | {r['vmax']:.4g} ({r['vbound']:g}) | "
            f"{fmt(r.get('hgerror_max'))} | "
            f"{100 * e['mismatch']:+.2f} % | {'; '.join(other)} |")
    lines.append("")
    lines.append("Energy terms at the end (J): ")
    lines.append("")
    lines.append("| case | host | mode | ranks | external work | kinetic | elastic | plastic | viscous | hourglass | fracture | contact |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for key in sorted(data):
        r, e = data[key], data[key]["energy"]
        lines.append(f"| {key.split('.')[0]} | {r.get('host', '-')} | {r['mode']} | {r['ranks']} | {e['external_work']:.4g} | "
                     f"{e['kinetic']:.4g} | {e['elastic']:.4g} | {e['plastic']:.4g} | "
                     f"{e['viscous']:.4g} | {e['hourglass']:.4g} | {fmt(e.get('fracture'), '{:.4g}')} | "
                     f"{fmt(e.get('contact'), '{:.4g}')} |")
forg = []
forging = [(c, ROOT / "build" / "forging" / f"{c}-quick" / "summary.json")
           for c in ("pipe", "yoke", "fourarm", "crank")]
forging = [(c, json.loads(f.read_text())) for c, f in forging if f.exists()]
if len(forging) == 4:    # all four cases, or the table is kept as it is
    forg += ["Forging cases over the whole stroke (examples/forging, quick resolution; "
              "`stability` of build/forging/CASE-quick/summary.json; W = the dies' work, "
              "E = the billet's energy, E_c = the energy the contacts took up):", "",
              "| case | host | ranks | particles | steps | stroke | resets | NaN/Inf | lost | "
              "det F <= 0 | min det F | max overlap / l0 | v max (bound) m/s | W (J) | E (J) | "
              "E_c (J) | friction (J) | (W - E - E_c) / W | wall s |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c, r in forging:
        st = r["stability"]
        fr = (st.get("energy_terms_J") or {}).get("friction")
        bal = st["energy_balance_rel_error"] if st.get("contact_energy_J") is not None else None
        forg.append(
            f"| {c} | {r['host']} | {r['mpi_ranks']} | {r['particles']}"
            f"{'' if r.get('symmetry', 'full') in (None, 'full') else ' (' + r['symmetry'] + ')'}"
            f" | {r['steps']} | "
            f"{r['stroke_pct']:.0f} % | {st['resets']} | {'YES' if st['nan_or_inf'] else 'no'} | "
            f"{st['particles_lost']} | {st['detF_nonpositive_end']} | {st['min_detF_end']:.3f} | "
            f"{fmt(st['max_overlap_over_l0'])} | {fmt(st['max_particle_speed'], '{:.4g}')} "
            f"({st['speed_bound']:g}) | {fmt(st['work_dies_J'], '{:.1f}')} | "
            f"{fmt(st['energy_sum_J'], '{:.1f}')} | {fmt(st.get('contact_energy_J'), '{:.1f}')} | "
            f"{fmt(fr, '{:.1f}')} | {fmt(None if bal is None else 100 * bal, '{:+.3f}')} % | "
            f"{r['wall_time_s']:.0f} |")
badl = []
for b in sorted(src.glob("bad_input.*.json")):
    r = json.loads(b.read_text())
    if badl:
        badl.append("")
    badl.append(f"Bad-input catalogue on host {r['host']}, {r.get('ranks', 1)} MPI rank(s): "
                f"{r['passed']} of {r['size']} cases pass "
                 f"({r['styles']} styles; {r['number_cases']} malformed-number cases, each naming "
                 f"the style and keyword in its ERROR line; test_errors.py adds "
                 f"{r['also_in_test_errors']} more){'; failed: ' + ', '.join(r['failed']) if r['failed'] else ''}.")
# three blocks, each from its own runs; a block whose sources are absent here is kept as it is
text = doc.read_text()
for name, block in (("summary", lines), ("forging", forg), ("badinput", badl)):
    if not block:
        continue
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    head, _, rest = text.partition(begin)
    _, _, tail = rest.partition(end)
    text = head + begin + "\n" + "\n".join(block) + "\n" + end + tail
doc.write_text(text)
print(f"wrote {doc}")
