"""Hard non-forging cases stay numerically stable, with numbers.

Cases: a steel bar hitting a rigid STL die at 300 m/s, a soft bar hitting it at 250 m/s
(a Taylor impact, with and without reference resets), a tension bar pulled to separation
(pair_coeff failure stretch), an elastic body vibrating freely, a spinning free body, and
an upsetting at the edges of the documented parameter ranges (skr 1.5, reset up 0.8,
hourglass 0, viscosity q1 0). Each reports: NaN/Inf, particles lost, particles with det F
<= 0 (the pair's log warnings), the largest die penetration relative to l0, the largest
particle speed against a stated bound, and the energy balance

    external work = kinetic + elastic + plastic + viscous + hourglass + fracture work
                    + contact energy

(compute tlsph/energy; external work = the dies' work f_die[10] or the work of the
prescribed boundary motion; contact energy = what the die contacts took up, f_die[14]:
stored penalty energy and damping), as the mismatch relative to the largest energy term;
the fracture work is compute tlsph/energy column 7 (the stored energy broken bonds take
with them, in its sum column 6). Every case asserts the balance to 2 %. Each case also
reports the largest hourglass error (compute
tlsph/hgerror, every step) and, where it uses resets, how many there were and where (the
per-particle reset count of fix tlsph/state at the end: min, max, mean, and the box of the
particles with the most).

CI runs short versions on 1 rank. TLSPH_STABILITY_FULL=1 (make stability) runs the long
versions (the vibration for 100k steps) on 1 and 2 ranks, and the four forging cases of
examples/forging over their whole stroke at the quick resolution on 2 ranks (the pipe with
its 21 resets, the four-arm and the yoke with flash to full closure, the crank); their
numbers are the `stability` part of build/forging/CASE-quick/summary.json (doc/forging.md),
held to the same bounds: no NaN, no lost particle, det F > 0, die overlap below 0.2 l0,
particle speed below 5 x the press speed, and the energy balance (dies' work = billet
energy + contact energy) within 2 %; and to the credibility bounds of doc/credibility.md:
the particles' volumes consistent with the space they fill (drift-free crowding ratio of
the complete-kernel particles: median within 2 % of 1, 95th percentile of its deviation
within 5 %; total particle volume within 1 % of the initial one) and the numerical
dissipation (viscous + hourglass work) below 5 % of the dies' work. CI runs their first
4-8 % (test_forging.py). Every
non-forging run writes its numbers to build/stability/summary.json (one entry per case
and rank count; the file is merged).
"""
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np
import pytest

import stlgen
from conftest import BUILD, HOST, ROOT, STEEL, header, lmp, read_dump
from test_impact import SCENES as IMPACT_SCENES, bar_impact

FULL = os.environ.get("TLSPH_STABILITY_FULL", "") not in ("", "0")
RANKS = [1, 2] if FULL else [1]
OUT = BUILD.parent / "stability"
C0 = 5994.0    # dilatational speed of the steel, mm/ms (sqrt((K + 4G/3)/rho0))
J2 = STEEL + " strength j2 0.5 0.002"

ENERGY = """
compute en all tlsph/energy
variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax all reduce max v_vmag
compute hg all tlsph/hgerror
compute hgmax all reduce max c_hg
fix hgmax all ave/time 1 1 1 c_hgmax file hg.txt
thermo_style custom step time atoms c_en[1] c_en[2] c_en[3] c_en[4] c_en[5] c_en[6] c_en[7] c_vmax {extra}
thermo_modify format float %.15g lost warn
"""


def impact(full, Ec=80):
    # a 4 x 4 x 10 steel bar at 300 m/s onto a rigid plane (E_c 80 GPa, the paper's value,
    # or 200), J2 plasticity, viscosity and hourglass control; it rebounds, so the contact
    # is empty at the end. The largest overlap (bound 0.2 l0) is set by the contact law's
    # stiffening beyond R/5 = 0.1 l0 (tlsph_contact.h): 0.186 l0 at E_c 80 (0.257 with
    # the plain Hertz law, independent of the time step), 0.151 at 200 (0.171)
    steps = 3000 if full else 1200
    s = header(box="-4 8 -4 8 -2 40", region="0 3 0 3 0 9", boundary="f f f",
               coeff=J2 + " skr 2.01 viscosity 0.6 0 hourglass 10") + f"""
displace_atoms all move 0.5 0.5 0.6 units box
velocity all set 0 0 -300
fix die all tlsph/die plane.stl stiffness {Ec}
fix int all tlsph/integrate cfl 0.3
variable pen equal f_die[13]
fix pen all ave/time 1 1 1 v_pen file pen.txt
""" + ENERGY.format(extra="f_die[10] f_die[11] f_die[14]") + f"thermo 20\nrun {steps}\n"
    return s, dict(vbound=400.0, external="f_die[10]", contact="f_die[14]", stl=True)


def tension(full):
    # a 3 x 3 x 16 bar, both end layers pulled apart at 5 m/s each (fix setforce + velocity
    # set), bonds fail at 3 % stretch: it separates into two pieces (documented separation)
    steps = 8000 if full else 5000
    s = header(box="-4 8 -4 8 -40 60", region="0 2 0 2 0 15", boundary="f f f",
               coeff=J2 + " skr 2.01 viscosity 0.6 0 hourglass 10 failure stretch 0.03") + f"""
region top block INF INF INF INF 14.5 INF
region bot block INF INF INF INF INF 0.5
group top region top
group bot region bot
velocity top set 0 0 5
velocity bot set 0 0 -5
fix ft top setforce 0 0 0
fix fb bot setforce 0 0 0
fix int all tlsph/integrate
timestep 5e-5
compute dmg all tlsph/damage
compute dmax all reduce max c_dmg
variable power equal "5*f_fb[3] - 5*f_ft[3]"
fix wext all ave/time 1 1 1 v_power file power.txt
""" + ENERGY.format(extra="v_power c_dmax") + f"thermo 20\nrun {steps}\n" + \
        "write_dump all custom final.dump id z modify format float %.15g\n"
    return s, dict(vbound=50.0, external="power", separation=True)


def vibration(full):
    # an elastic 4 x 4 x 12 bar with the velocity of its first bending mode (tip 2 m/s),
    # free, no viscosity: kinetic and elastic energy exchange, their sum must stay
    steps = 100000 if full else 4000
    s = header(box="-4 8 -4 8 -4 16", region="0 3 0 3 0 11", boundary="f f f",
               coeff=STEEL + " skr 2.01 hourglass 10") + f"""
variable vb atom "2.0*(z/11.0)^2"
velocity all set v_vb 0 0
velocity all zero linear
fix int all tlsph/integrate cfl 0.3
""" + ENERGY.format(extra="") + f"thermo {steps // 200}\nrun {steps}\n"
    return s, dict(vbound=10.0, external=None)


def spin(full):
    # a free 6 x 6 x 4 block spinning about z at 10 rad/ms (rim speed ~60 m/s), with J2,
    # viscosity and hourglass control: no external work, energy and angular momentum stay
    steps = 6000 if full else 2000
    s = header(box="-8 8 -8 8 -4 6", region="-2.5 2.5 -2.5 2.5 0 3", boundary="f f f",
               coeff=J2 + " skr 2.01 viscosity 0.6 0 hourglass 10") + f"""
velocity all set 0 0 0
variable wx atom -10*y
variable wy atom 10*x
velocity all set v_wx v_wy 0
fix int all tlsph/integrate cfl 0.3
variable lz equal angmom(all,z)
""" + ENERGY.format(extra="v_lz") + f"thermo 20\nrun {steps}\n"
    return s, dict(vbound=100.0, external=None, angmom="v_lz")


def edges(full):
    # upsetting of a 6 x 6 x 6 block between two frictionless dies at the documented edges:
    # skr 1.5, reset up 0.8, hourglass 0, viscosity q1 0 (q2 0.5 kept), 20 % height
    steps = 4000 if full else 2000
    s = header(box="-6 12 -6 12 -2 10", region="0 5 0 5 0 5", boundary="f f f",
               coeff=J2 + " skr 1.5 viscosity 0 0.5 hourglass 0") + f"""
fix low all tlsph/die plane.stl translate 0 0 -0.5 stiffness 80
variable dz equal "-1.2*time/{steps * 5e-5}"
fix top all tlsph/die plane.stl translate 0 0 5.5 stiffness 80 move 0 0 v_dz
fix reset all tlsph/reset up 0.8
fix int all tlsph/integrate
timestep 5e-5
variable pen equal "f_low[13]*(f_low[13]>f_top[13]) + f_top[13]*(f_top[13]>=f_low[13])"
fix pen all ave/time 1 1 1 v_pen file pen.txt
variable wdie equal f_low[10]+f_top[10]
variable econ equal f_low[14]+f_top[14]
""" + ENERGY.format(extra="v_wdie v_econ f_reset[1] f_reset[2]") + f"thermo 20\nrun {steps}\n" + \
        "write_dump all custom resets.dump id x y z f_state[24] modify format float %.15g\n"
    return s, dict(vbound=50.0, external="v_wdie", contact="v_econ", stl=True, resets=True)


def taylor(full, resets):
    # a soft, hardening bar (radius 2 mm, 12 mm long, l0 0.5 mm, sigma_y 0.1 GPa, H 0.1 GPa,
    # the paper's viscosity and hourglass settings) hits a rigid plane at 250 m/s and
    # flattens to about twice its radius at the impact face (unittest/python/test_impact.py
    # for the short version): without resets (cut_factor 3 for the stretched bonds), or
    # with resets at up 0.5 (cut_factor 2.5, room for the flattened rim's widened
    # supports); the full version runs to rest, the CI one through the first 5 mm
    t_end = 0.04 if full else 0.01
    scene = IMPACT_SCENES["resets" if resets else "no_resets"]
    extra = "f_die[10] f_die[14] v_length v_foot" + (" f_reset[1] f_reset[2]" if resets else "")
    s = bar_impact(t_end, **scene) + \
        "variable length equal bound(all,zmax)-bound(all,zmin)\n" \
        "variable foot equal bound(all,xmax)\n" + ENERGY.format(extra=extra) + \
        "thermo 50\nrun 100000\n"
    if resets:
        s += "write_dump all custom resets.dump id x y z f_state[24] modify format float %.15g\n"
    return s, dict(vbound=350.0, external="f_die[10]", contact="f_die[14]", stl=True,
                   resets=resets, shape=True)


CASES = {"impact_300ms": impact, "taylor_250ms": lambda full: taylor(full, False),
         "taylor_250ms_resets": lambda full: taylor(full, True), "impact_300ms_Ec200": lambda full: impact(full, 200), "tension_separation": tension, "vibration": vibration,
         "spin": spin, "parameter_edges": edges}


def measure(name, run, opts):
    th = run.thermo()
    out = run.out
    cols = [k for k in th if k not in ("Step",)]
    finite = all(np.all(np.isfinite(th[k])) for k in cols)
    detf = [int(m) for m in re.findall(r"(\d+) particles? with det F <= 0", out)]
    lost = int(th["Atoms"][0] - th["Atoms"][-1])
    res = dict(steps=int(th["Step"][-1]), atoms=int(th["Atoms"][0]), finite=bool(finite),
               lost=lost, detF_warnings=len(detf), detF_particles=int(sum(detf)),
               vmax=float(np.nanmax(th["c_vmax"])), vbound=opts["vbound"],
               nan_or_error=bool(run.errors()))
    pen_file = run.cwd / "pen.txt"
    if pen_file.exists():
        pen = np.loadtxt(pen_file)[:, 1]
        res["max_penetration_l0"] = float(pen.max() / 1.0)    # l0 = 1 mm
    e = th["c_en[6]"]
    e0 = e[0]
    if opts["external"] == "power":
        p = np.loadtxt(run.cwd / "power.txt")
        t_step = 5e-5
        w = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:, 1] + p[:-1, 1]) * t_step)])
        wext = w[-1]
    elif opts["external"]:
        wext = th[opts["external"]][-1]
    else:
        wext = 0.0
    contact = float(th[opts["contact"]][-1]) if "contact" in opts else 0.0
    scale = max(np.abs(e).max(), abs(wext), 1e-300)
    res["energy"] = dict(initial=float(e0), final=float(e[-1]), external_work=float(wext),
                         kinetic=float(th["c_en[1]"][-1]), elastic=float(th["c_en[2]"][-1]),
                         plastic=float(th["c_en[3]"][-1]), viscous=float(th["c_en[4]"][-1]),
                         hourglass=float(th["c_en[5]"][-1]), fracture=float(th["c_en[7]"][-1]),
                         contact=contact, mismatch=float((e[-1] - e0 + contact - wext) / scale))
    if "angmom" in opts:
        L = th[opts["angmom"]]
        res["angmom_drift"] = float(np.abs(L - L[0]).max() / abs(L[0]))
    res["hgerror_max"] = float(np.loadtxt(run.cwd / "hg.txt")[:, 1].max())
    if opts.get("resets"):
        res["resets"] = int(th["f_reset[1]"][-1])
        res["last_reset_step"] = int(th["f_reset[2]"][-1])
        res["resets_per_particle"] = reset_counts(read_dump(run.cwd / "resets.dump"))
    if opts.get("shape"):    # the bar's length and foot radius (its widest x), start and end
        res["length_mm"] = [float(th["v_length"][0]), float(th["v_length"][-1])]
        res["foot_radius_mm"] = [float(th["v_foot"][0]), float(th["v_foot"][-1])]
    if opts.get("separation"):
        res["max_damage"] = float(th["c_dmax"][-1])
        z = np.sort(read_dump(run.cwd / "final.dump")["z"])
        res["largest_gap_l0"] = float(np.diff(z).max())    # between two z layers, l0 = 1
    return res


def reset_counts(d):
    # per-particle reset counts (fix tlsph/state column 24) and where the most were
    n = d["f_state[24]"]
    most = n == n.max()
    where = None if n.max() == 0 else " ".join(
        f"{c} {d[c][most].min():.3g}..{d[c][most].max():.3g}" for c in ("x", "y", "z"))
    return dict(min=int(n.min()), max=int(n.max()), mean=float(n.mean()), most_at=where)


def save(key, res):
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / "summary.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    data[key] = res
    path.write_text(json.dumps(data, indent=1, sort_keys=True))


@pytest.mark.parametrize("np_ranks", RANKS)
@pytest.mark.parametrize("name", list(CASES))
def test_hard_case(tmp_path, name, np_ranks):
    script, opts = CASES[name](FULL)
    if opts.get("stl"):
        stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane(half=30.0, n=1))
    run = lmp(script, tmp_path, np_ranks=np_ranks, check=False)
    assert run.rc == 0, run.out[-3000:]
    res = measure(name, run, opts)
    res["mode"] = "full" if FULL else "ci"
    res["ranks"] = np_ranks
    res["host"] = HOST
    save(f"{name}.{HOST}.np{np_ranks}.{res['mode']}", res)
    assert res["finite"] and not res["nan_or_error"]
    assert res["lost"] == 0
    assert res["detF_particles"] == 0, res
    assert res["vmax"] < opts["vbound"], res
    if "max_penetration_l0" in res:
        assert res["max_penetration_l0"] < 0.2, res
    if "angmom_drift" in res:
        assert res["angmom_drift"] < 1e-6, res
    if opts.get("separation"):
        assert res["largest_gap_l0"] > 2.01, res    # separated: no bond spans the gap (skr 2.01)
    assert abs(res["energy"]["mismatch"]) < 0.02, res["energy"]



FORGING = ["pipe", "yoke", "fourarm", "crank"]
MIN_STROKE_PCT = {"pipe": 99.0, "yoke": 99.0, "fourarm": 99.0, "crank": 99.0}


@pytest.mark.skipif(not FULL, reason="whole forging strokes run only in make stability")
@pytest.mark.parametrize("name", FORGING)
def test_forging_full_stroke(name):
    sys.path.insert(0, str(ROOT / "examples" / "forging"))
    import run_case
    case = run_case.load_case(name)
    out = BUILD.parent / "forging" / f"{name}-quick"
    run_case.run(case, "quick", HOST, 2, out, quiet=True)
    s = run_case.postprocess(case, out, "quick")
    st = s["stability"]
    assert s["stroke_pct"] >= MIN_STROKE_PCT[name], s["stroke_pct"]
    assert not st["nan_or_inf"] and st["particles_lost"] == 0, st
    assert st["detF_nonpositive_end"] == 0 and st["min_detF_over_rows"] > 0, st
    assert st["max_overlap_over_l0"] < 0.2, st
    assert st["speed_ok"], st
    assert abs(st["energy_balance_rel_error"]) < 0.02, st
    assert abs(st["energy_balance_worst_row"]) < 0.02, st    # over the whole stroke
    vc = s["volume_consistency"]
    assert vc["interior_particles"] > 1000, vc
    assert abs(vc["crowding_median"] - 1) < 0.02 and vc["crowding_p95_abs_dev"] < 0.05, vc
    assert abs(vc["volume_over_initial"] - 1) < 0.01, vc
    assert s["dissipation_share"] < 0.05, s["dissipation_share"]
    if name == "pipe":
        # against forming theory: the punch force holds a plateau over the second half of
        # the stroke within 10 % of the empirical backward-extrusion estimate (measured
        # -7.5 to -3.8 %) and within 5 % of the axisymmetric finite-element solution
        # (bench/extrusion_reference.py; measured -0.5 to +3.4 %, both at the pipe's cfl
        # 0.6), and the extruded wall is free above the working zone (its radial pressure
        # 4-20 mm above the punch face below a fifth of the flow stress; measured
        # 0.013-0.060 GPa) with the shank behind the punch's land untouched
        th, dl = s["against_theory"], s["die_loads"]
        assert all(abs(r - 1) < 0.10 for r in th["second_half_over_estimate"]), th
        assert all(abs(r - 1) < 0.05 for r in th["second_half_over_finite_element"]), th
        above = [p for band, p in dl["wall_radial_pressure_GPa_by_height_above_punch_face_mm"].items()
                 if band != "0-4"]
        assert len(above) >= 3 and max(above) < 0.2 * 0.5, dl
        assert dl["punch_shank_force_kN"] < 1.0, dl


@pytest.mark.skipif(not FULL, reason="the half-height upsetting at l0 0.75 runs only in make stability")
def test_upsetting_with_friction_to_half_height_without_resets(tmp_path):
    # test_die_upsetting.py's check at l0 1 mm, here at 0.75 mm (bench/upset_convergence.py,
    # mu 0.3, no resets, cut_factor 3): within 5 % of the finite-element solution at 10, 15,
    # 20, 30, 40, 50 % reduction (measured -1.4, -1.9, -1.6, -0.8, -1.8, -4.2 %)
    sys.path.insert(0, str(ROOT / "bench"))
    import upset_convergence as uc
    r = uc.measure(0.75, 0.3, None, tmp_path, uc.fe_solution(0.3), cut=3.0)
    assert r["max_reduction"] > 0.5, r
    assert np.abs(np.array(list(r["error"].values()), dtype=float)).max() < 0.05, r["error"]


def test_fracture_work_continues_across_restart(tmp_path):
    # the tension bar's fracture work (compute tlsph/energy column 7) is written to the
    # restart file by fix tlsph/state and continued: a run continued from step 1000 (after
    # the separation) ends with the tallies of the uninterrupted 1200-step run
    script, _ = tension(False)
    tail = "run 5000\n"
    head = script[:script.index(tail)].replace("thermo 20", "thermo 100")
    full = lmp(head + "restart 1000 rst.*\nrun 1200\n", tmp_path / "full")
    cont = f"""
read_restart {tmp_path / "full" / "rst.1000"}
neighbor 0.3 bin
comm_modify vel yes
fix state all tlsph/state
fix ft top setforce 0 0 0
fix fb bot setforce 0 0 0
fix int all tlsph/integrate
compute en all tlsph/energy
thermo_style custom step c_en[1] c_en[2] c_en[3] c_en[4] c_en[5] c_en[6] c_en[7]
thermo_modify format float %.15g
thermo 100
run 1200 upto
"""
    part = lmp(cont, tmp_path / "cont")
    a, b = full.thermo(), part.thermo()
    assert a["c_en[7]"][-1] < -0.01    # the bar separated: bonds broke before step 1000
    for k in (3, 4, 7):
        assert b[f"c_en[{k}]"][-1] == pytest.approx(a[f"c_en[{k}]"][-1], rel=1e-9), k
