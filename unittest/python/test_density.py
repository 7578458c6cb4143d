"""compute tlsph/density: the SPH volume fraction over its initial value, 1 where the
particle volumes follow the motion. Oracles: a homogeneous compression with reference
resets (volumes and positions shrink together: 1), two bodies pushed into each other
(each body's det F stays 1 while the overlap holds twice the volume: 2), and the same
numbers on 1 and 2 MPI ranks. The volume-consistency penalty of pair tlsph acts on the
same measure: it keeps bodies that are not partners from passing through each other."""
import numpy as np
import pytest

from conftest import header, lmp, read_dump

COMPRESS = """
fix x0 all store/state 0 x y z
variable s equal "1 - v_rate*time"
variable zero atom 0.0
variable dx atom "(v_s - 1)*(f_x0[1] - 3.5)"
variable dy atom "(v_s - 1)*(f_x0[2] - 3.5)"
variable dz atom "(v_s - 1)*(f_x0[3] - 3.5)"
variable vx atom "-v_rate*(f_x0[1] - 3.5)"
variable vy atom "-v_rate*(f_x0[2] - 3.5)"
variable vz atom "-v_rate*(f_x0[3] - 3.5)"
fix m all move variable v_dx v_dy v_dz v_vx v_vy v_vz
"""


def compress(tmp_path, nranks):
    # every particle follows x = 3.5 + s (X - 3.5): J = s^3 = 0.857 at the end, with resets
    steps, dt, rate = 400, 1e-5, 0.05 / (400 * 1e-5)
    script = header(box="-1 9 -1 9 -1 9", region="-0.25 7.75 -0.25 7.75 -0.25 7.75") + f"""
fix reset all tlsph/reset every 100
variable rate equal {rate}
{COMPRESS}
compute rho all tlsph/density
compute F all tlsph/defgrad total
timestep {dt}
dump d all custom {steps} out.dump id x y z c_rho c_F[10] f_state[24]
dump_modify d format float %.15g
run {steps}
"""
    lmp(script, tmp_path, np_ranks=nranks)
    return read_dump(tmp_path / "out.dump")


@pytest.mark.parametrize("nranks", [1, 2])
def test_homogeneous_compression_keeps_the_ratio_at_one(tmp_path, nranks):
    d = compress(tmp_path, nranks)
    s = 1 - 0.05
    np.testing.assert_allclose(d["c_F[10]"], s ** 3, rtol=1e-9)
    assert d["f_state[24]"].min() == 4    # four resets carried the volumes
    # interior: the kernel (support 2.01) is whole around particles 2 layers in
    X = (np.c_[d["x"], d["y"], d["z"]] - 3.5) / s + 3.5
    inner = np.all((X > 1.9) & (X < 5.1), axis=1)
    assert inner.sum() == 64
    r = d["c_rho"]
    # the sum over the shrunken lattice with a fixed support differs from the initial one
    # only by the lattice quadrature error of the kernel (measured 2e-3 here)
    np.testing.assert_allclose(r[inner], 1.0, atol=5e-3)
    # every particle, surface included: its own initial sum is the reference
    np.testing.assert_allclose(r, 1.0, atol=0.03)
    if nranks == 2:
        ref = compress(tmp_path / "one", 1)
        np.testing.assert_allclose(r, ref["c_rho"], rtol=1e-12)


def test_interpenetrating_bodies_read_two(tmp_path):
    # two blocks 3 apart when the partners are built (beyond the support 2.01: never
    # partners, and no reset rebuilds them); the second moves rigidly half a block into the
    # first. Each keeps det F = 1 while the overlap holds twice the particle volume
    script = header(box="-1 27 -1 9 -1 9", region="-0.25 11.75 -0.25 7.75 -0.25 7.75") + """
region b block 13.75 25.75 -0.25 7.75 -0.25 7.75
create_atoms 1 region b
group b region b
compute rho all tlsph/density
compute rhoa all tlsph/density affine
compute F all tlsph/defgrad
fix m b move linear -8000 -500 0
timestep 1e-6
dump d all custom 1000 out.dump id x y z c_rho c_F[10] c_rhoa
dump_modify d format float %.15g
run 1000
"""
    lmp(script, tmp_path)
    d = read_dump(tmp_path / "out.dump")
    np.testing.assert_allclose(d["c_F[10]"], 1.0, atol=1e-9)
    x, y, z = d["x"], d["y"], d["z"]
    # whole kernels (support 2.01) in y and z, and in x away from the overlap's ends
    core = (y > 2.4) & (y < 5.6) & (z > 1.9) & (z < 5.1)
    overlap = core & (x > 8.4) & (x < 9.6)
    alone = core & (((x > 1.9) & (x < 3.6)) | ((x > 14.4) & (x < 15.6)))
    assert overlap.sum() >= 8 and alone.sum() >= 8
    # 1 + the second lattice's sum (offset by half a spacing) over the first's: 1.97
    np.testing.assert_allclose(d["c_rho"][overlap], 2.0, atol=0.05)
    np.testing.assert_allclose(d["c_rho"][alone], 1.0, atol=1e-9)
    # against the affinely moved neighbourhood (here each body's own, at rest): the same
    np.testing.assert_allclose(d["c_rhoa"][overlap], 2.0, atol=0.05)
    np.testing.assert_allclose(d["c_rhoa"][alone], 1.0, atol=1e-9)


COLLIDE = """
region b block 8.75 14.75 -0.25 5.75 -0.25 5.75
create_atoms 1 region b
group b region b
group a subtract all b
velocity b set -200 0 0
compute en all tlsph/energy
fix int all tlsph/integrate
timestep 2e-5
variable gap equal "bound(b,xmin) - bound(a,xmax)"
variable px equal "mass(all)*vcm(all,x)"
variable vb equal "vcm(b,x)"
thermo_style custom step v_gap c_en[6]
thermo_modify format float %.17g
fix p all print 50 "${gap} ${px} ${vb} $(c_en[6]:%.17g) $(c_en[1]:%.17g)" file p.txt screen no
run 2500
write_dump all custom final.dump id x y z modify format float %.17g
"""


def collide(tmp_path, kc, nranks=1):
    # two blocks 4 apart (beyond the support 2.01: never partners), the second flying into
    # the first at 200 m/s; free flight would carry it 10 mm, through the first block
    coeff = "rho0 7.7e-6 E 210 nu 0.3 skr 2.01" + (f" consistency {kc}" if kc else "")
    script = header(box="-1 16 -1 7 -1 7", region="-0.25 5.75 -0.25 5.75 -0.25 5.75",
                    coeff=coeff) + COLLIDE
    lmp(script, tmp_path, np_ranks=nranks)
    return np.loadtxt(tmp_path / "p.txt", comments="#")


def test_consistency_keeps_bodies_that_are_not_partners_apart(tmp_path):
    """The volume-consistency penalty (pair_coeff consistency) is a conservative repulsion
    wherever particles crowd denser than their volumes allow, partners or not: two blocks
    that would pass through each other collide elastically, with energy conserved to 1e-3
    (measured 1e-5) and momentum to round-off, and the same on 1 and 2 MPI ranks."""
    free = collide(tmp_path / "free", 0)
    assert free[:, 0].min() < -3.0    # without it the blocks interpenetrate
    p = collide(tmp_path / "kc", 1.0)
    gap, px, vb, etot, ekin = p.T
    assert gap.min() > 0.5            # the surfaces repel at kernel range (measured 1.19)
    # equal elastic blocks exchange their velocities: the flying one stops (measured -0.3
    # m/s of 200), and during the collision half the kinetic energy was stored
    assert abs(vb[-1]) < 2.0
    assert ekin.min() < 0.6 * ekin[0]
    assert np.abs(px - px[0]).max() < 1e-10 * abs(px[0])
    assert np.abs(etot - etot[0]).max() < 1e-3 * etot[0]
    collide(tmp_path / "kc2", 1.0, nranks=2)
    a, b = read_dump(tmp_path / "kc" / "final.dump"), read_dump(tmp_path / "kc2" / "final.dump")
    for c in "xyz":
        np.testing.assert_allclose(a[c], b[c], atol=1e-9)


def test_consistency_ratio_stays_one_in_a_distorting_homogeneous_flow(tmp_path):
    """An isochoric stretch x, y -> s x, s y, z -> z / s^2 to s = 1.25 (axial strain 0.45)
    with four reference resets: the SPH volume fraction over its initial value drifts by the
    lattice quadrature error of the kernel (percent), while the consistency ratio, which
    compares it with the same sum for the affinely moved neighbourhood, stays 1 to round-off
    on every particle, surface included, and the penalty stores no energy."""
    steps, dt = 400, 1e-5
    rate = 0.25 / (steps * dt)
    script = header(box="-4 12 -4 12 -4 12", region="-0.25 7.75 -0.25 7.75 -0.25 7.75",
                    coeff="rho0 7.7e-6 E 210 nu 0.3 skr 2.01 consistency 0.3") + f"""
fix reset all tlsph/reset every 100
variable rate equal {rate}
fix x0 all store/state 0 x y z
variable s equal "1 + v_rate*time"
variable dx atom "(v_s - 1)*(f_x0[1] - 3.5)"
variable dy atom "(v_s - 1)*(f_x0[2] - 3.5)"
variable dz atom "(1/(v_s*v_s) - 1)*(f_x0[3] - 3.5)"
variable vx atom "v_rate*(f_x0[1] - 3.5)"
variable vy atom "v_rate*(f_x0[2] - 3.5)"
variable vz atom "-2*v_rate/(v_s*v_s*v_s)*(f_x0[3] - 3.5)"
fix m all move variable v_dx v_dy v_dz v_vx v_vy v_vz
compute rho all tlsph/density
compute rhoa all tlsph/density affine
compute en all tlsph/energy
timestep {dt}
dump d all custom {steps} out.dump id x y z c_rho c_rhoa f_state[31] f_state[24]
dump_modify d format float %.17g
thermo_style custom step pe c_en[2]
run {steps}
"""
    r = lmp(script, tmp_path)
    d = read_dump(tmp_path / "out.dump")
    assert d["f_state[24]"].min() == 4
    drift = np.abs(d["c_rho"] - 1.0)
    assert np.median(drift) > 1e-3    # the plain ratio drifts (the oracle can tell)
    np.testing.assert_allclose(d["f_state[31]"], 1.0, atol=1e-10)
    np.testing.assert_allclose(d["c_rhoa"], 1.0, atol=1e-10)
