"""The plugin works with stock atom_style atomic (per-type mass) and sphere (per-atom rmass),
with volumes from mass/rho0 or given: the same scene gives the same motion to round-off."""
import numpy as np

from conftest import STEEL, lmp, read_dump

SCENE = """
units si
boundary s s s
atom_style {style}
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block 0 6 0 6 0 8
create_box 1 box
create_atoms 1 box
{mass}
pair_style tlsph
pair_coeff 1 1 {coeff}
fix state all tlsph/state {state}
velocity all ramp vz -5 5 z 0 8
fix int all tlsph/integrate cfl 0.3
run 300
write_dump all custom final.dump id x y z vx vy vz f_state[4] modify format float %.17g
"""
COEFF = STEEL + " skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10"


def test_atomic_and_sphere_agree(tmp_path):
    atomic = SCENE.format(style="atomic", mass="mass 1 7.7e-6", coeff=COEFF, state="")
    # sphere: rmass per atom (diameter 1, density chosen so that rmass = 7.7e-6)
    rho = 7.7e-6 / (np.pi / 6)
    sphere = SCENE.format(style="sphere", mass=f"set group all density {rho:.17g}",
                          coeff=COEFF, state="")
    given = SCENE.format(style="atomic", mass="mass 1 7.7e-6", coeff=COEFF,
                         state="volume 1.0")
    for name, script in [("atomic", atomic), ("sphere", sphere), ("given", given)]:
        lmp(script, tmp_path / name)
    a = read_dump(tmp_path / "atomic/final.dump")
    for other in ("sphere", "given"):
        b = read_dump(tmp_path / f"{other}/final.dump")
        np.testing.assert_allclose(b["f_state[4]"], 1.0, rtol=1e-12)    # V = m/rho0 = 1 mm^3
        for c in ["x", "y", "z", "vx", "vy", "vz"]:
            assert np.abs(a[c] - b[c]).max() <= 1e-9 * max(np.abs(a[c]).max(), 1.0), (other, c)
    assert np.abs(a["vz"]).max() > 1.0    # it moved
