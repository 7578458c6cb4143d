"""Material separation (oracle 6): a notched steel bar pulled apart separates at
the notch, with no NaN, damage localised there, and broken bonds that stay broken."""
import numpy as np

from conftest import lmp, read_dump, read_print

SCRIPT = """
units si
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block -1 6 -1 6 -2 24
create_box 1 box
region bar block 0 4 0 4 0 20
region notch block -1 1.5 -1 6 9.5 10.5
create_atoms 1 region bar
delete_atoms region notch
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 strength j2 0.5 0.5 &
                viscosity 0.6 0 hourglass 10 failure plastic_strain 0.15 failure stretch 0.5
fix state all tlsph/state
fix z0 all store/state 0 z
region top block INF INF INF INF 19.5 INF
region bot block INF INF INF INF INF 0.5
group top region top
group bot region bot
group free subtract all top bot
fix mt top move linear 0 0 20
fix mb bot move linear 0 0 -20
fix int free tlsph/integrate
{reset}
timestep 4e-5
compute d all tlsph/damage
compute ftop top reduce sum fz
fix p all print 10 "$(step) $(c_ftop:%.10g)" file force.txt screen no
run 5000
dump dd all custom 1 out.dump id x y z vx vy vz c_d f_state[12] f_state[26] f_z0
dump_modify dd format float %.15g
run 0
"""


def check_separated(tmp_path):
    d = read_dump(tmp_path / "out.dump")
    f = read_print(tmp_path / "force.txt")
    for c in ["x", "y", "z", "vx", "vy", "vz"]:
        assert np.isfinite(d[c]).all()
    assert len(d["z"]) == 515    # no particle lost
    peak = np.abs(f[:, 1]).max()
    assert peak > 5.0    # about sigma_y x the notched section (2.5 x 4 mm^2) in kN
    # after separation the pulled end carries almost nothing (ringing of the free half)
    assert np.abs(f[-100:, 1]).mean() < 0.1 * peak
    # a gap opened across the notch: no particle between the two halves
    zs = np.sort(d["z"])
    gaps = np.diff(zs)
    k = np.argmax(gaps)
    assert gaps[k] > 2.0
    assert abs(0.5 * (zs[k] + zs[k + 1]) - 10.0) < 4.0
    # damage is localised at the notch (reference position z0 = 10)
    z0, dmg = d["f_z0"], d["c_d"]
    assert (dmg > 0.5).sum() >= 10
    assert np.abs(z0[dmg > 0.5] - 10.0).max() < 3.0
    assert dmg[np.abs(z0 - 10.0) > 5.0].max() == 0.0
    return d


def test_notched_bar_separates_at_the_notch(tmp_path):
    lmp(SCRIPT.replace("{reset}", ""), tmp_path)
    check_separated(tmp_path)


def test_broken_bonds_do_not_heal_at_resets(tmp_path):
    script = SCRIPT.replace("{reset}", "fix reset all tlsph/reset up 0.4")
    lmp(script, tmp_path)
    d = check_separated(tmp_path)
    assert d["f_state[26]"].sum() > 0    # broken-bond tags kept through the resets


def test_separation_on_two_ranks(tmp_path):
    lmp(SCRIPT.replace("{reset}", ""), tmp_path, np_ranks=2)
    check_separated(tmp_path)
