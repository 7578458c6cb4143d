"""A fast impact on a rigid die at the default adaptive time step (fix tlsph/integrate
cfl 0.3): a soft, hardening bar (sigma_y 0.1 GPa, H 0.1 GPa, the paper's viscosity and
hourglass settings) hits a flat fix tlsph/die at 250 m/s and flattens to about twice its
radius at the impact face; without resets (cut_factor 3 for the stretched bonds) and with
fix tlsph/reset up 0.5 (cut_factor 2.5: room for the widened supports of the flattened
rim, whose partners otherwise end up in a plane at a reset; with cut_factor 1.5 their F
lost its rank and the bar blew up, measured).

Oracles:
- no particle inverts (det F > 0 everywhere, no "det F <= 0" warning) and none is lost;
- energy balance: the billet's total energy (compute tlsph/energy, dissipated work
  included) plus the energy the contact holds stays the initial kinetic energy within 2 %;
- the bar shortens and its foot spreads (a bar that bounced off elastically, or one that
  stopped early, does neither);
- 1 and 2 ranks give the same shape.
The time step's CFL length is each particle's spacing l0 times its stretch
sqrt(3 / tr C^-1): with l0 alone (before) the impact face's flattened particles inverted
from step 727 on, and the energy grew from 37.6 J to 490 J (measured on this scene).
"""
import numpy as np
import pytest

import stlgen
from conftest import lmp

L0 = 0.5


def bar_impact(t_end, v=250.0, cut=3.0, reset=""):
    """The scene up to its run, one continuous run that stops past t_end (the output
    steps are multiples of 50; test_stability.py runs it to rest)."""
    return f"""
units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {L0} bin
lattice sc {L0}
region box block -8 8 -8 8 -1 14 units box
create_box 1 box
region bar cylinder z 0 0 2 0 12 units box
create_atoms 1 region bar
mass 1 {7.85e-6 * L0 ** 3}
pair_style tlsph cut_factor {cut}
pair_coeff 1 1 rho0 7.85e-6 E 210 nu 0.3 skr 2.01 strength j2 0.1 0.1 viscosity 0.6 0 hourglass 10
fix state all tlsph/state
displace_atoms all move 0 0 0.3 units box
fix die all tlsph/die plane.stl stiffness 80
velocity all set 0 0 -{v} units box
{reset}
fix int all tlsph/integrate cfl 0.3
variable t equal time
fix stop all halt 50 v_t > {t_end} error continue
"""


def impact_script(t_end, **scene):
    return bar_impact(t_end, **scene) + """
compute dg all tlsph/defgrad
compute jmin all reduce min c_dg[10]
compute e all tlsph/energy
variable zmax equal bound(all,zmax)
variable foot equal bound(all,xmax)
variable balance equal c_e[6]+f_die[15]
fix h all print 50 "$(time:%.10g) $(c_jmin:%.10g) $(v_balance:%.12g) $(atoms) $(v_zmax:%.10g) $(v_foot:%.10g)" file hist.txt screen no
run 100000
"""


SCENES = {"no_resets": dict(cut=3.0), "resets": dict(cut=2.5, reset="fix reset all tlsph/reset up 0.5")}


@pytest.fixture(scope="module")
def impacts(tmp_path_factory):
    out = {}
    for scene, args in SCENES.items():
        for ranks in (1, 2):
            d = tmp_path_factory.mktemp(f"impact_{scene}_{ranks}")
            stlgen.write_ascii(d / "plane.stl", stlgen.plane())
            run = lmp(impact_script(0.02, **args), d, np_ranks=ranks)
            out[scene, ranks] = (run.out, np.loadtxt(d / "hist.txt"))
    return out


@pytest.mark.parametrize("ranks", [1, 2])
@pytest.mark.parametrize("scene", list(SCENES))
def test_fast_impact_inverts_no_particle_and_keeps_its_energy(impacts, scene, ranks):
    out, h = impacts[scene, ranks]
    t, jmin, balance, atoms, zmax, foot = h.T
    assert "det F <= 0" not in out
    assert t[-1] > 0.02
    assert jmin.min() > 0.5, jmin.min()
    assert np.all(atoms == atoms[0])
    e0 = balance[0]
    assert np.abs(balance - e0).max() < 0.02 * e0, np.abs(balance - e0).max() / e0
    # measured (both scenes): the bar from 12.3 to 8.0 mm long, its foot from 2.0 to 4.2 mm
    assert "pseudo-inverse" not in out
    assert zmax[-1] < 0.7 * zmax[0], zmax[-1]
    assert foot[-1] > 1.8 * foot[0], foot[-1]


@pytest.mark.parametrize("scene", list(SCENES))
def test_fast_impact_shape_does_not_depend_on_the_rank_count(impacts, scene):
    a, b = impacts[scene, 1][1][-1], impacts[scene, 2][1][-1]
    assert abs(a[4] - b[4]) < 1e-3 * a[4] and abs(a[5] - b[5]) < 1e-3 * a[5], (a, b)
