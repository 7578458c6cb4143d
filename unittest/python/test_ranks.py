"""Rank-count independence of a scene with every per-particle history the plugin keeps:
reference resets, a moving die with friction, self-contact and bond failure. The same
upsetting runs on 1, 2 and 4 ranks, on a 1 x 1 x 4 processor grid, with particles and
their partner state moved between ranks mid-run by `balance` (shift) and by `fix balance`
(rcb, tiled communication), and continued from a restart written on 2 ranks and read on 3;
every run must end where the 1-rank run ends, to round-off. `make test` runs the 4-rank
case; TLSPH_STABILITY_FULL=1 (`make stability`) runs them all, with 8 ranks too."""
import os

import numpy as np
import pytest

import stlgen
from conftest import STEEL, header, lmp, read_dump

# 7 x 9 x 9 steel block upset between a fixed and a moving plane (20 m/s, friction 0.2);
# bonds stretched by 15 % since the last reset break (72 of them over the run, 2 resets)
COEFF = (STEEL + " skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10 "
         "failure stretch 0.15")
DIES = """
fix reset all tlsph/reset up 0.2
fix low all tlsph/die plane.stl stiffness 80 friction 0.2
fix top all tlsph/die plane.stl translate 0 0 9 stiffness 80 friction 0.2 velocity 0 0 -20
fix sc all tlsph/selfcontact stiffness 80
fix int all tlsph/integrate cfl 0.3
variable nr equal f_reset[1]
variable nb atom f_state[26]
compute nbroken all reduce sum v_nb
thermo 500
thermo_style custom step dt v_nr c_nbroken f_top[3]
"""
HALF = 1000
OUT = ("write_dump all custom final.dump id x y z vx vy vz f_state[12] f_state[24] f_state[26] "
       "modify format float %.17g")


def scene(pre="", mid="", end=f"run {HALF}\n{OUT}"):
    """The upsetting: pre before the box, mid after the first half, end after it."""
    text = header(box="-8 14 -8 14 -1 10", region="0 6 0 8 0 8", coeff=COEFF) + DIES
    text = text.replace("comm_modify vel yes\n", "comm_modify vel yes\n" + pre)
    # create_atoms numbers atoms by rank; sorted in space, the IDs are the same on any count
    text = text.replace("pair_style tlsph", "reset_atoms id sort yes\npair_style tlsph")
    return text + f"run {HALF}\n{mid}{end}\n"


RESTART = f"""
read_restart half.restart
comm_modify vel yes
fix state all tlsph/state
{DIES}
run {HALF}
{OUT}
"""


def run(path, script, nranks=1):
    stlgen.write_ascii(path / "plane.stl", stlgen.plane(half=30.0, n=2, z=-0.5))
    lmp(script, path, np_ranks=nranks)


def assert_same_end(reference, path, keys):
    """The run in path ended where the reference did: keys equal, positions to 1e-8 mm."""
    b = read_dump(path / "final.dump")
    for k in keys:
        np.testing.assert_array_equal(reference[k], b[k], k)
    for c in "xyz":
        assert np.abs(reference[c] - b[c]).max() < 1e-9 * 10, c


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("np1")
    run(d, scene())
    return read_dump(d / "final.dump")


FULL = os.environ.get("TLSPH_STABILITY_FULL", "") not in ("", "0")
VARIANTS = {
    "np4": (4, scene()),
}
LONG = {
    "np2": (2, scene()),
    "np8": (8, scene()),
    "np4_grid_1x1x4": (4, scene(pre="processors 1 1 4\n")),
    "np2_balance_shift": (2, scene(mid="balance 1.0 shift z 10 1.0\n")),
    "np3_fix_balance_rcb": (3, scene(pre="comm_style tiled\n",
                                     mid="fix bal all balance 200 1.0 rcb\n")),
}
if FULL:
    VARIANTS.update(LONG)


def test_reference_scene_exercises_resets_and_failure(reference):
    assert reference["f_state[24]"].max() >= 2        # particles took part in 2+ resets
    assert reference["f_state[26]"].sum() > 0         # bonds broke


@pytest.mark.parametrize("name", list(VARIANTS))
def test_same_result_on_other_rank_counts_and_decompositions(tmp_path, reference, name):
    nranks, script = VARIANTS[name]
    run(tmp_path, script, nranks)
    # the same particles, each with the same resets (column 24) and broken bonds (26)
    assert_same_end(reference, tmp_path, ["id", "f_state[24]", "f_state[26]"])


@pytest.mark.skipif(not FULL, reason="make stability (TLSPH_STABILITY_FULL=1)")
def test_restart_written_on_2_ranks_continues_on_3(tmp_path, reference):
    run(tmp_path, scene(end="write_restart half.restart"), 2)
    lmp(RESTART, tmp_path, np_ranks=3)
    assert_same_end(reference, tmp_path, ["f_state[26]"])
