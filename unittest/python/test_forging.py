"""The forging examples (examples/forging): each case runs the first few percent
of its stroke at the coarse `test` resolution on 1 rank, through the same run_case.py that
`make demo` uses (dies from manifold3d/trimesh, LAMMPS, post-processing).

Checks per case: LAMMPS ran to the requested stroke without NaN and without losing
particles; the press force builds up from zero while the die closes and is of the size a
yield-stress estimate gives; every output file is written; the dump and the die maps
load in OVITO with the documented properties; the stability numbers (NaN, lost
particles, det F, die overlap, particle speed, die work and energy) are in the summary,
and the dies' work balances the billet's energy plus the contact energy within 2 %.
"""
import math
import sys

import numpy as np
import pytest

from conftest import HOST, ROOT

FORGING = ROOT / "examples" / "forging"
sys.path.insert(0, str(FORGING))
# percent of the stroke (every press die starts just at first contact); the crank's billet,
# nudged by its slow die, leaves both dies for a while before 4 % (test resolution)
STOP = {"pipe": 4.0, "yoke": 4.0, "fourarm": 4.0, "crank": 8.0}


@pytest.fixture(scope="module")
def forging_run(tmp_path_factory):
    import run_case
    done = {}

    def get(name):
        if name not in done:
            case = run_case.load_case(name)
            out = tmp_path_factory.mktemp(name)
            run_case.run(case, "test", HOST, 1, out, stop=STOP[name], nframes=50, quiet=True)
            done[name] = (case, out, run_case.postprocess(case, out, "test"))
        return done[name]
    return get


CASES = ["pipe", "yoke", "fourarm", "crank"]


@pytest.mark.parametrize("name", CASES)
def test_case_runs_the_first_percent_of_its_stroke(forging_run, name):
    import forging as fg
    case, out, s = forging_run(name)
    assert s["finite"], "NaN or inf in the last dump frame"
    assert s["lost_particles"] == 0 and s["particles"] == s["particles_created"] > 1000
    assert STOP[name] <= s["stroke_pct"] < STOP[name] + 5.0
    d = fg.read_csv(out / "force_stroke.csv")
    assert all(np.isfinite(v).all() for v in d.values())
    # the press force builds up from zero once the die touches the billet
    f = d["force_kN"]
    assert f[0] == pytest.approx(0.0, abs=1e-9) and f[-1] > 0
    k = len(f) // 3
    assert k >= 3 and f[-k:].mean() > 1.5 * f[:k].mean(), f
    # sizes: sigma_y x the press's cross-section (the billet's plan area under a flat die)
    sy = case.MATERIAL["sigma_y"]
    area = {"pipe": math.pi * 7.0 ** 2, "yoke": 44.0 * 18.0,
            "fourarm": math.pi * 6.0 ** 2, "crank": 47.0 * 14.7}[name]
    assert s["peak_force_kN"] < 4.0 * sy * area
    if name == "pipe":      # a punch indenting a confined billet: above uniaxial yield
        assert f[-1] > 1.2 * sy * area
    if name == "fourarm":   # hot billet upset in its channel: about its yield load
        assert 0.7 * sy * area < f[-3:].mean() < 2.0 * sy * area
    # the crank's billet, still bending elastically into the cavity, has not yielded yet
    assert (0.0 if name == "crank" else 1e-6) <= s["max_plastic_strain"] < 1.5
    assert s["max_abs_detF_minus_1"] < 0.1
    assert 0.0 <= s["flash_fraction"] < 0.25 and 0.0 <= s["die_fill_fraction"] <= 1.0
    if hasattr(case, "impression"):    # the closed impression, voxelised at l0 / 4, against its
        # volume computed with manifold3d (from the generated dies: yoke 9264, crank 9555
        # mm^3; the four-arm's cavity between its punches at the end of the stroke)
        ref = (case.impression_solid(case.RES["test"]).volume() if name == "fourarm" else
               {"yoke": 9264.0, "crank": 9555.0}[name])
        assert abs(s["fill"]["cavity_mm3"] / ref - 1) < 0.02, s["fill"]
        assert 0.0 <= s["fill"]["volumetric_fill"] <= 1.0, s["fill"]
    # stability numbers are in the summary and sane this early in the stroke
    st = s["stability"]
    assert not st["nan_or_inf"] and st["particles_lost"] == 0 and st["detF_nonpositive_end"] == 0
    assert 0.5 < st["min_detF_end"] <= 1.0 + 1e-6
    assert 0.0 < st["max_overlap_over_l0"] < st["contact_radius_over_l0"]
    assert st["max_overlap_vtp_mm"] <= st["max_overlap_mm"] * (1 + 1e-5)   # printed %.6g
    assert st["speed_ok"] and st["max_particle_speed"] > 0
    assert st["work_dies_J"] > 0 and st["energy_sum_J"] > 0
    # energy balance: die work = billet energy + what the contacts took up
    assert st["contact_energy_J"] > 0
    assert abs(st["energy_balance_rel_error"]) < 0.02, st
    assert abs(st["energy_balance_worst_row"]) < 0.02, st


@pytest.mark.parametrize("name", CASES)
def test_every_output_is_written_and_loads_in_ovito(forging_run, name):
    import forging as fg
    from ovito.io import import_file
    case, out, s = forging_run(name)
    for f in ["force_stroke.csv", "force_stroke.png", "summary.json", "log.lammps",
              f"{name}.dump"] + [f"{die}.stl" for die in case.DIES]:
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    pipe = import_file(str(out / f"{name}.dump"))
    assert pipe.source.num_frames >= 2
    data = pipe.compute(pipe.source.num_frames - 1)
    p = data.particles
    assert p.count == s["modelled_particles"] == s["particles"] // s["copies"]    # the model
    names = set(p.keys())
    for prop in ["Position", "Velocity", "Aspherical Shape", "Orientation", "von_mises",
                 "plastic_strain", "plastic_strain_rate", "partners", "exx", "eyz",
                 "density_ratio", "crowding"]:
        assert prop in names, (prop, names)
    assert any(n.lower() == "detf" for n in names)
    shape = np.asarray(p["Aspherical Shape"])
    assert np.all(shape > 0.2 * case.RES["test"])          # semi-axes ~ l0/2 x stretches
    for die in case.DIES:
        vtp = fg.last_vtp(out, die)
        assert vtp is not None, die
        mesh = import_file(str(vtp)).compute().surfaces["mesh"]
        assert mesh.faces.count > 10
        contact = np.asarray(mesh.faces["Contact"])
        pressure = np.asarray(mesh.faces["Pressure"])
        assert np.all(pressure[contact == 0] == 0)
    # the press die has touched the billet by now
    press = fg.read_vtp(fg.last_vtp(out, case.PRESS))[2]
    assert press["Contact"].sum() > 0


@pytest.mark.parametrize("name", CASES)
def test_volumes_stay_consistent_on_the_prefix(forging_run, name):
    # the particles' volumes fill the space they occupy (compute tlsph/density): the
    # interior density ratio within 2 % of 1 (median) and 5 % (95th percentile), and the
    # total particle volume within 1 % of the initial one
    case, out, s = forging_run(name)
    vc = s["volume_consistency"]
    assert vc["interior_particles"] > 100, vc
    assert abs(vc["density_ratio_median"] - 1) < 0.02, vc
    assert vc["density_ratio_p95_abs_dev"] < 0.05, vc
    assert abs(vc["volume_over_initial"] - 1) < 0.01, vc
