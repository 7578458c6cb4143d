"""fix tlsph/symmetry oracles: a model cut on its symmetry planes, with mirror images across
them, is the whole part's solution restricted to the model, to round-off.

The scene is an upsetting between two flat STL dies with Coulomb friction 0.3 (so the
cylinder barrels and every particle moves in all three directions) and the forging method:
viscosity with the volumetric switch, hourglass control, the volume consistency and surface
loads. A quarter (planes x 0 and y 0) must give the whole cylinder's press force / 4 and the
whole cylinder's particle motion in that quarter; a half below a plane away from the origin
the same; resets rebuild the bonds across the planes; 1 and 2 ranks and a restart agree.
"""
import numpy as np
import pytest

import stlgen
from conftest import STEEL, lmp, read_dump

L0 = 0.75
METHOD = "viscosity 0.6 0.0 switch hourglass 1 consistency 0.3"
# the lattice offset by half a spacing: no particle lies on a plane through the origin
PREAMBLE = f"""
units si
atom_style atomic
atom_modify map array
comm_modify vel yes
boundary s s s
lattice sc {L0} origin 0.5 0.5 0.5"""


def upset(tmp_path, region, planes="", np_ranks=1, reset="", steps=800, restart_at=0, cx=0.0):
    """Upsetting of a cylinder of radius 4.5 and height 4.5 centred on x = cx, y = 0 (the
    lattice offset by half a spacing, so no particle lies on a plane through the axis),
    the top die moving down at 20 m/s. region: the part of the cylinder modelled. The dies'
    facets are symmetric about the cylinder's axis too (an edge off the symmetry breaks it
    by about 1e-3 in the stresses, in the whole model as in a cut one)."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    stlgen.write_binary(tmp_path / "plane.stl", stlgen.plane(half=20.0, n=4))
    sym = f"fix sym all tlsph/symmetry {planes}" if planes else ""
    head = PREAMBLE + f"""
region box block -12 12 -12 12 -1 6 units box
create_box 1 box
region cyl cylinder z {cx} 0 4.5 0 4.5 units box
region cut block {region} INF INF units box
region part intersect 2 cyl cut
create_atoms 1 region part
mass 1 {7.7e-6 * L0 ** 3}
"""
    pair = f"""
pair_style tlsph
pair_coeff 1 1 {STEEL} skr 2.01 strength j2 0.5 0.002 {METHOD}
"""
    fixes = f"""
fix state all tlsph/state
{sym}
fix low all tlsph/die plane.stl translate {cx} 0 0 stiffness 80 damping 0.5 friction 0.3 surface yes
fix top all tlsph/die plane.stl translate {cx} 0 4.5 stiffness 80 damping 0.5 friction 0.3 &
    surface yes velocity 0 0 -20 stroke 1.0
{reset}
fix int all tlsph/integrate cfl 0.3
compute st all tlsph/stress
"""
    tail = """
print "FORCE $(f_top[3]:%.15g)"
write_dump all custom final.dump id x y z vx vy vz c_st[1] c_st[3] c_st[4] modify format float %.17g
"""
    if restart_at:    # the same run, stopped, written and read back on the way
        lmp(head + pair + fixes + f"run {restart_at}\nwrite_restart mid.restart\n", tmp_path)
        script = "read_restart mid.restart\ncomm_modify vel yes\n" + fixes + \
            f"run {steps - restart_at}\n" + tail
    else:
        script = head + pair + fixes + f"run {steps}\n" + tail
    run = lmp(script, tmp_path, np_ranks=np_ranks)
    force = float(next(l.split()[1] for l in run.out.splitlines() if l.startswith("FORCE")))
    return force, read_dump(tmp_path / "final.dump"), run


def matched(part, whole, keep):
    """The whole model's particles in the modelled part, in the order of part's (matched by
    final position, which agree far closer than a spacing)."""
    sel = keep(whole)
    pos = np.column_stack([whole[c][sel] for c in "xyz"])
    out = {}
    idx = [int(np.argmin(np.linalg.norm(pos - np.array([part["x"][k], part["y"][k], part["z"][k]]),
                                        axis=1))) for k in range(len(part["x"]))]
    for c in whole:
        out[c] = whole[c][sel][idx]
    return out


COLS = ["x", "y", "z", "vx", "vy", "vz", "c_st[1]", "c_st[3]", "c_st[4]"]


def worst(a, b):
    return max(np.abs(a[c] - b[c]).max() / max(np.abs(b[c]).max(), 1e-300) for c in COLS)


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    return upset(tmp_path_factory.mktemp("whole"), "INF INF INF INF")


def test_quarter_model_is_the_whole_part_in_its_quarter(tmp_path, whole):
    F_whole, d_whole, _ = whole
    F, d, run = upset(tmp_path, "0 INF 0 INF", planes="x 0 y 0")
    assert len(d["x"]) * 4 == len(d_whole["x"])
    assert F_whole > 20.0    # the dies are loaded (kN)
    assert 4 * F == pytest.approx(F_whole, rel=1e-8), (4 * F, F_whole)
    m = matched(d, d_whole, lambda w: (w["x"] > 0) & (w["y"] > 0))
    assert worst(d, m) < 1e-8, worst(d, m)
    # the mirror images are not output, and the friction barrelled the cylinder
    assert d["x"].min() > 0 and d["y"].min() > 0
    assert np.hypot(d["x"], d["y"]).max() > 4.5 + 0.1


def test_half_model_below_a_plane_off_the_origin(tmp_path):
    # the material below x = 1.5 (the side is taken from the atoms), plane not through 0
    F_whole, d_whole, _ = upset(tmp_path / "whole", "INF INF INF INF", cx=1.5, steps=400)
    F, d, _ = upset(tmp_path / "half", "INF 1.5 INF INF", planes="x 1.5", cx=1.5, steps=400)
    assert 2 * F == pytest.approx(F_whole, rel=1e-8), (2 * F, F_whole)
    m = matched(d, d_whole, lambda w: w["x"] < 1.5)
    assert worst(d, m) < 1e-8, worst(d, m)


def test_resets_rank_counts_and_restart_keep_the_quarter_exact(tmp_path, whole):
    reset = "fix rs all tlsph/reset every 300"
    F_whole, d_whole, _ = upset(tmp_path / "whole", "INF INF INF INF", reset=reset)
    F1, d1, run = upset(tmp_path / "q1", "0 INF 0 INF", planes="x 0 y 0", reset=reset)
    F2, d2, _ = upset(tmp_path / "q2", "0 INF 0 INF", planes="x 0 y 0", reset=reset, np_ranks=2)
    Fr, dr, _ = upset(tmp_path / "qr", "0 INF 0 INF", planes="x 0 y 0", reset=reset,
                      restart_at=450)
    assert F_whole != pytest.approx(whole[0], rel=1e-6)    # the resets changed the run
    assert 4 * F1 == pytest.approx(F_whole, rel=1e-8), (4 * F1, F_whole)
    assert worst(d1, matched(d1, d_whole, lambda w: (w["x"] > 0) & (w["y"] > 0))) < 1e-8
    # 2 ranks: 1e-12 measured. Atom IDs differ between rank counts: matched by position
    assert F2 == pytest.approx(F1, rel=1e-9), (F1, F2)
    assert worst(d2, matched(d2, d1, lambda w: w["x"] > 0)) < 1e-9
    # the restarted run rebuilds its neighbour lists at other steps, so its sums run in
    # another order: 7e-8 measured here, 6e-7 for the same scene without the planes
    assert Fr == pytest.approx(F1, rel=1e-7), (F1, Fr)
    assert worst(dr, d1) < 1e-6, worst(dr, d1)


def cube(tmp_path, lo, planes=""):
    """A steel cube [-3, 3]^3 (or the part from lo up) released from a uniform expansion,
    v = 5 x m/s per mm: it rings elastically in every direction."""
    sym = f"fix sym all tlsph/symmetry {planes}\n" if planes else ""
    script = PREAMBLE + f"""
region box block -4 4 -4 4 -4 4 units box
create_box 1 box
region part block {lo} 3 {lo} 3 {lo} 3 units box
create_atoms 1 region part
mass 1 {7.7e-6 * L0 ** 3}
variable vx atom 5*x
variable vy atom 5*y
variable vz atom 5*z
velocity all set v_vx v_vy v_vz
pair_style tlsph
pair_coeff 1 1 {STEEL} skr 2.01 {METHOD}
fix state all tlsph/state
{sym}fix int all tlsph/integrate cfl 0.3
compute st all tlsph/stress
run 300
print "COPIES $({'f_sym' if planes else 1})"
write_dump all custom final.dump id x y z vx vy vz c_st[1] c_st[3] c_st[4] modify format float %.17g
"""
    run = lmp(script, tmp_path)
    return read_dump(tmp_path / "final.dump"), run


def test_eighth_model_of_a_ringing_cube(tmp_path):
    d_whole, _ = cube(tmp_path / "whole", -3)
    d, run = cube(tmp_path / "eighth", 0, planes="x 0 y 0 z 0")
    assert "COPIES 8" in run.out
    assert len(d["x"]) * 8 == len(d_whole["x"])
    m = matched(d, d_whole, lambda w: (w["x"] > 0) & (w["y"] > 0) & (w["z"] > 0))
    assert worst(d, m) < 1e-8, worst(d, m)
    assert np.abs(d["c_st[1]"]).max() > 0.05    # it is stressed (GPa)
