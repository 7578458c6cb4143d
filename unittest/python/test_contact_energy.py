"""Contact energy of fix tlsph/die and fix tlsph/selfcontact: the work a die does
on the billet equals the change of the billet's energy plus the energy the contact takes
up (column 14 of the die, 5 of the self-contact): stored penalty energy (15 / 6), damping
and friction (16).

Oracles:
- without damping or friction the contact is conservative: the energy it takes up from
  the trapezoid of force x displacement equals the closed-form stored energy U(delta)
  at every step, also past delta_s = 0.1 l0 where the law stiffens (200 m/s impact);
  billet energy + U stays constant;
- with damping the contact energy exceeds the stored one by what the damping took;
- a block pressed and sheared between two dies with friction, plasticity, viscosity and
  hourglass control: sum of die work = billet energy change + contact energies, on 1 and
  2 ranks alike; the friction work is positive.
"""
import numpy as np
import pytest

import stlgen
from conftest import STEEL, header, lmp
from test_selfcontact import BLOCKS

EC = 80.0


def history(path):
    return np.loadtxt(path, comments="#")


def rebound_script(v, damping, steps, die=""):
    return header(box="-2 6 -2 6 -2 6", region="0 3 0 3 0 3") + f"""
displace_atoms all move 0 0 0.6 units box
fix die all tlsph/die plane.stl stiffness {EC} damping {damping} {die}
velocity all set 0 0 -{v}
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
fix hist all ave/time 1 1 1 c_e[6] f_die[10] f_die[13] f_die[14] f_die[15] f_die[16] file hist.txt format " %.15g"
run {steps}
"""


# measured: |contact - stored| 1.1e-4 and 1.3e-3 of the kinetic energy; billet + stored
# 7e-5 and 2.9e-3 (at 200 m/s the billet's own tally drifts 2.6e-3 over the impact)
@pytest.mark.parametrize("v,tol,die", [(5.0, 5e-4, ""), (200.0, 5e-3, ""),
                                       (5.0, 5e-4, "surface yes")])
def test_conservative_contact_energy_is_the_stored_energy(tmp_path, v, tol, die):
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    lmp(rebound_script(v, 0.0, 3000 if v < 50 else 600, die), tmp_path)
    h = history(tmp_path / "hist.txt")
    e, w, pen, ec, es, ef = h[:, 1:].T
    e0 = e[0]
    assert np.all(w == 0) and np.all(ef == 0)    # fixed die, no friction
    assert es.max() > 0.3 * e0    # the contact held a good part of the energy
    if v > 50:
        assert pen.max() > 0.1    # past delta_s = 0.2 R = 0.1 mm: the stiffened branch
    assert np.abs(ec - es).max() < tol * e0, np.abs(ec - es).max() / e0
    assert np.abs(e + es - e0).max() < tol * e0, np.abs(e + es - e0).max() / e0
    assert es[-1] == 0 and abs(ec[-1]) < tol * e0    # rebounded: nothing left in the contact


# rebounds on a curved and on an edged die (measured |contact - stored| and |billet +
# stored - initial|, of the kinetic energy):
# - a faceted cylinder (24 facets of 7.5 degrees over its upper half, radius 4) under the
#   block: the surface load's reach follows the die normal smoothed across the facets'
#   edges, and its turning is in the force (6e-5 with every die option; 4.7e-4 for
#   |contact - stored| when the contact energy took the work of the spread load at the
#   surface point's velocity instead of each atom's);
# - a 90-degree ridge (two faces of a roof, a crease) under a column of the block: the
#   particles above the ridge line are closest to the edge, where either face is nearest,
#   and the surface load takes the closest-point direction, the same from both faces
#   (0.24 with the nearest face's own normal, which flips between them); the turning of
#   that direction is left out of the force (1.7e-4 with the surface load, 3.5e-5 with
#   it in the force; 3.4e-5 with the centre load)
@pytest.mark.parametrize("segments,x0", [(24, 1.5), (2, 1.0)], ids=["cylinder", "ridge"])
@pytest.mark.parametrize("die", ["", "surface yes", "oriented yes", "surface yes oriented yes"])
def test_rebound_on_faceted_die_conserves_energy(tmp_path, segments, x0, die):
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.cylinder(4.0, 6.0, segments, x0=x0, z0=-4.0))
    lmp(rebound_script(5.0, 0.0, 3000, die), tmp_path)
    h = history(tmp_path / "hist.txt")
    e, w, pen, ec, es, ef = h[:, 1:].T
    e0 = e[0]
    assert es.max() > 0.2 * e0    # the contact held a good part of the energy
    assert np.abs(ec - es).max() < 2.5e-4 * e0, np.abs(ec - es).max() / e0
    assert np.abs(e + es - e0).max() < 2.5e-4 * e0, np.abs(e + es - e0).max() / e0


# a soft block stretched by 10 % across the die after its reference is set (s = 1.1: the
# surface load's reach saturates there, and the load moves to the centre by the share the
# reach's gradient gives). Measured |contact - stored|: 0.037 of the largest stored
# energy; 0.44 when the load was spread as if the reach still followed s.
def test_rebound_of_stretched_block_conserves_energy(tmp_path):
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    lmp(header(box="-2 6 -2 6 -2 8", region="0 3 0 3 0 3",
               coeff="rho0 7.7e-6 E 0.05 nu 0.3 skr 2.01") + """
run 0
variable sz atom 0.1*z
displace_atoms all move 0 0 v_sz units box
displace_atoms all move 0 0 0.6 units box
fix die all tlsph/die plane.stl stiffness 0.5 damping 0 surface yes
velocity all set 0 0 -5
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
fix hist all ave/time 1 1 1 c_e[6] f_die[10] f_die[13] f_die[14] f_die[15] f_die[16] file hist.txt format " %.15g"
run 6000
""", tmp_path)
    e, w, pen, ec, es, ef = history(tmp_path / "hist.txt")[:, 1:].T
    assert es.max() > 0.2 * e[0] and es[-1] == 0    # a real contact, then rebounded
    assert np.abs(ec - es).max() < 0.1 * es.max(), np.abs(ec - es).max() / es.max()


# a block thrown at a soft die (stiffness 0.001) faster than the contact can stop it within
# the contact distance R = 0.5: the particle centres cross the die surface, up to 0.4
# deep. With oriented yes the die knows its inside from the facets' winding and keeps
# pushing the centres out (overlap R + depth), the block rebounds and the contact is
# conservative; without it the force turns round once a centre has crossed and the block
# goes through. Three dies: the plane's 2 x 2 cells put the block over their inner edges
# and vertex; on the faceted cylinder a crossed centre is near several facets, whose own
# closest points (on their edges) must not decide the side, and with the cylinder shifted
# (x0 1.0) a particle column crosses right at a facet edge, where the block also starts
# to spin and ring (rebound speed 28.6 m/s) and only the energies are checked.
# Measured: |contact - stored| and |billet + stored - initial| below 3.8e-5 of the
# kinetic energy, the rebound speed within 1e-5 of 30 m/s, at the centres and the surface
# points alike (at the facet edge |contact - stored| was 1.0e-2 when the contact energy
# took the spread load's work at the surface point's velocity, though the billet +
# stored energy was kept to 3.8e-5).
@pytest.mark.parametrize("shape,x0", [("plane", 0.0), ("cylinder", 1.5), ("cylinder", 1.0)],
                         ids=["plane", "cylinder", "facet-edge"])
@pytest.mark.parametrize("die", ["", "surface yes"])
@pytest.mark.parametrize("oriented", ["yes", "no"])
def test_oriented_die_pushes_crossed_centres_out(tmp_path, shape, x0, die, oriented):
    mesh = stlgen.plane() if shape == "plane" else stlgen.cylinder(4.0, 6.0, 24, x0=x0, z0=-4.0)
    stlgen.write_ascii(tmp_path / "plane.stl", mesh)
    v = 30.0
    lmp(header(box="-4 8 -4 8 -8 6", region="0 3 0 3 0 3") + f"""
displace_atoms all move 0 0 0.6 units box
fix die all tlsph/die plane.stl stiffness 0.001 damping 0 {die} oriented {oriented}
velocity all set 0 0 -{v}
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
variable zmin equal bound(all,zmin)
variable vz equal vcm(all,z)
fix hist all ave/time 1 1 1 c_e[6] f_die[13] f_die[14] f_die[15] v_zmin v_vz file hist.txt format " %.15g"
run 2500
""", tmp_path)
    e, pen, ec, es, zmin, vz = history(tmp_path / "hist.txt")[:, 1:].T
    if oriented == "no":
        assert zmin[-1] < -2.0 and vz[-1] < -0.9 * v    # through the die
        return
    assert pen.max() > 0.75    # the centres went 0.25 or more past the surface
    assert zmin[-1] > 1.0 and es[-1] == 0    # rebounded
    if x0 != 1.0:
        assert abs(vz[-1] - v) < 1e-4 * v, vz[-1]
    assert np.abs(ec - es).max() < 1e-4 * e[0], np.abs(ec - es).max() / e[0]
    assert np.abs(e + es - e[0]).max() < 1e-4 * e[0], np.abs(e + es - e[0]).max() / e[0]


def test_damped_contact_dissipates(tmp_path):
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    lmp(rebound_script(5.0, 0.5, 3000), tmp_path)
    h = history(tmp_path / "hist.txt")
    e, w, pen, ec, es, ef = h[:, 1:].T
    e0 = e[0]
    assert es[-1] == 0 and ec[-1] > 0.05 * e0    # it left, the damping kept energy
    assert np.all(ec - es > -1e-3 * e0)    # the damping never gives energy back
    assert np.abs(e + ec - e0).max() < 2e-3 * e0, np.abs(e + ec - e0).max() / e0


def press_script(die):
    return header(box="-4 12 -4 12 -2 8", region="0 5 0 5 0 3",
                  coeff=STEEL + " skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10") + f"""
displace_atoms all move 0 0 0.5 units box
fix low all tlsph/die plane.stl translate 2 2 0 stiffness {EC} damping 0.5 friction 0.3 {die}
fix top all tlsph/die plane.stl translate 2 2 4 stiffness {EC} damping 0.5 friction 0.3 {die} &
    velocity 3 0 -8
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
variable w equal f_low[10]+f_top[10]
variable ec equal f_low[14]+f_top[14]
variable ef equal f_low[16]+f_top[16]
variable es equal f_low[15]+f_top[15]
fix hist all ave/time 10 1 10 c_e[6] v_w v_ec v_es v_ef file hist.txt format " %.15g"
run 1500
"""


# the surface loads (surface yes) reach ghost partners: their shares go to the owners
@pytest.mark.parametrize("die", ["", "surface yes"])
def test_press_and_shear_energy_balance_on_1_and_2_ranks(tmp_path, die):
    res = {}
    for n in (1, 2):
        d = tmp_path / f"np{n}"
        d.mkdir()
        stlgen.write_ascii(d / "plane.stl", stlgen.plane(half=10.0, n=4))
        lmp(press_script(die), d, np_ranks=n)
        res[n] = history(d / "hist.txt")
    h = res[1]
    e, w, ec, es, ef = h[:, 1:].T
    assert w[-1] > 0 and ef[-1] > 0.01 * w[-1]    # pressed and sheared, friction worked
    assert np.all(ec - es - ef > -1e-3 * w[-1])    # damping dissipates
    bal = (w - ec - (e - e[0])) / w[-1]
    assert np.abs(bal).max() < 1e-3    # measured 3.5e-5
    np.testing.assert_allclose(res[2][:, 1:], h[:, 1:], rtol=1e-8, atol=1e-12 * w[-1])


# two elastic blocks, 2.5 mm apart (not bonded), collide head-on at 2 x 5 m/s
SELF = BLOCKS + """fix sc all tlsph/selfcontact stiffness 80 {extra}
velocity a set 5 0 0
velocity b set -5 0 0
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
fix hist all ave/time 1 1 1 c_e[6] f_sc[2] f_sc[5] f_sc[6] file hist.txt format " %.15g"
run 6000
"""


@pytest.mark.parametrize("damping", [0.0, 0.5])
def test_selfcontact_energy(tmp_path, damping):
    lmp(SELF.format(extra=f"damping {damping}"), tmp_path)
    e, pairs, ec, es = history(tmp_path / "hist.txt")[:, 1:].T
    e0 = e[0]
    assert pairs.max() == 16 and es.max() > 0.3 * e0 and es[-1] == 0    # touched, apart
    assert np.abs(e + ec - e0).max() < 1e-3 * e0, np.abs(e + ec - e0).max() / e0
    if damping == 0.0:
        assert np.abs(ec - es).max() < 1e-3 * e0
    else:
        assert ec[-1] > 0.05 * e0 and np.all(ec - es > -1e-3 * e0)
