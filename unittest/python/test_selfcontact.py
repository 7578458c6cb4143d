"""fix tlsph/selfcontact (contact between particles that are not reference
partners): two separate elastic blocks collide head-on and rebound with momentum kept to
round-off and energy within 2 %, only the two facing layers touch (32 new contact events),
and 1 and 2 MPI ranks agree (the contact crosses the rank boundary)."""
import numpy as np
import pytest

from conftest import header, lmp, read_dump

# block a: x 0..3, block b: x 5.5..8.5; the 2.5 mm gap exceeds the support radius 2.01 mm,
# so pair tlsph does not bond them; contact at centre distance 2 R = 1 mm
BLOCKS = header(box="-2 10 -2 6 -2 6", region="0 3 0 3 0 3") + """
region b block 4.9 8.1 -0.1 3.1 -0.1 3.1 units box
create_atoms 1 region b
group b region b
displace_atoms b move 0.5 0 0 units box
group a subtract all b
"""
SCRIPT = BLOCKS + """fix sc all tlsph/selfcontact stiffness 80
velocity a set 5 0 0
velocity b set -5 0 0
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
variable px equal mass(all)*vcm(all,x)
variable va equal vcm(a,x)
variable vb equal vcm(b,x)
fix hist all ave/time 1 1 1 f_sc[1] f_sc[2] f_sc[4] file hist.txt
thermo_style custom step v_px v_va v_vb c_e[6] f_sc[1] f_sc[2] f_sc[3]
thermo_modify format float %.17g
thermo 6000
run 6000
write_dump all custom final.dump id x y z vx vy vz modify format float %.17g
"""


def test_blocks_collide_and_rebound(tmp_path):
    res = {}
    for n in (1, 2):
        run = lmp(SCRIPT, tmp_path / f"np{n}", np_ranks=n)
        res[n] = (run.thermo(), read_dump(tmp_path / f"np{n}" / "final.dump"),
                  np.loadtxt(tmp_path / f"np{n}" / "hist.txt"))
    th, d, hist = res[1]
    p_block = 64 * 7.7e-6 * 5.0
    assert np.abs(th["v_px"]).max() < 1e-12 * p_block
    assert th["v_va"][-1] < -4.5 and th["v_vb"][-1] > 4.5    # both rebounded
    assert th["c_e[6]"][-1] == pytest.approx(th["c_e[6]"][0], rel=0.02)
    assert th["f_sc[1]"][-1] == 0 and th["f_sc[3]"][-1] == 32    # apart; 2 x 16 events
    assert hist[:, 1].max() == 32 and hist[:, 2].max() == 16    # particles, pairs
    assert 0 < hist[:, 3].max() < 0.25
    d2 = res[2][1]
    for group in (["x", "y", "z"], ["vx", "vy", "vz"]):
        scale = max(np.abs(d[c]).max() for c in group)
        for c in group:
            assert np.abs(d[c] - d2[c]).max() < 1e-9 * scale, c
    assert res[2][0]["f_sc[3]"][-1] == 32
