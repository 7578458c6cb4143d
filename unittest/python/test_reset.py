"""Reference resets and cumulative strain (oracles 1-5): prescribed affine motions
with exact answers, a boundary-driven compression, rank-count and restart equivalence."""
import numpy as np

from conftest import STEEL, align, header, lmp, read_dump, read_print

J2 = STEEL + " skr 2.01 strength j2 0.5 0.002"
ZERO = "variable zero atom 0.0\n"


def run_affine(tmp_path, motion, steps, dt, reset, extra="", out_every=None, coeff=J2,
               pair_args=""):
    """All particles follow the prescribed affine motion; returns the last dump."""
    out_every = out_every or steps
    script = header(box="0 6 0 6 0 6", coeff=coeff, pair_args=pair_args) + ZERO + motion + f"""
{reset}
compute e all tlsph/strain total
compute e0 all tlsph/strain
compute s all tlsph/stress
compute F all tlsph/defgrad total
timestep {dt}
{extra}
dump d all custom {out_every} out.dump id x y z c_e[*] c_e0[*] c_s[*] c_F[10] f_state[12] f_state[24] &
    f_state[15] f_state[16] f_state[17] f_state[18] f_state[19] f_state[20] f_state[21] f_state[22] f_state[23] &
    f_state[32] f_state[33] f_state[34] f_state[35] f_state[36] f_state[37]
dump_modify d format float %.15g
run {steps}
"""
    return lmp(script, tmp_path)


SHEAR = """
fix y0 all store/state 0 y
variable g equal "v_rate*time"
variable dx atom "v_g*f_y0"
variable vx atom "v_rate*f_y0"
fix m all move variable v_dx v_zero v_zero v_vx v_zero v_zero
"""


def test_simple_shear_to_gamma_3_with_resets(tmp_path):
    steps, dt, gamma = 600, 1e-5, 3.0
    rate = gamma / (steps * dt)
    motion = f"variable rate equal {rate}\n" + SHEAR
    extra = ("compute emax all reduce max c_e0[4]\n"
             "variable nr equal f_reset[1]\n"
             "fix p all print 1 \"$(step) ${nr} $(c_emax:%.12g)\" file hist.txt screen no\n")
    # the acute corners of a block sheared to gamma = 3 (18 degrees) need wider supports
    # at their resets than the default ghost margin allows: cut_factor 2
    run_affine(tmp_path, motion, steps, dt, "fix reset all tlsph/reset up 0.5", extra,
               pair_args="cut_factor 2.0")
    d = read_dump(tmp_path / "out.dump")
    nres = d["f_state[24]"]
    assert nres.min() >= 5, nres.min()
    F = np.array([[1, gamma, 0], [0, 1, 0], [0, 0, 1]])
    E = 0.5 * (F.T @ F - np.eye(3))
    np.testing.assert_allclose(d["c_e[4]"], E[0, 1], rtol=0.01)
    np.testing.assert_allclose(d["c_e[2]"], E[1, 1], rtol=0.01)
    np.testing.assert_allclose(d["c_e[1]"], 0.0, atol=0.01 * E[1, 1])
    # each reset pushes the particle's cell forward with the reset's F: it stays the
    # initial sphere deformed by the cumulative F of the last reset, C = F_r F_r^T
    Fr = np.stack([d[f"f_state[{15 + k}]"] for k in range(9)], axis=1).reshape(-1, 3, 3)
    C = np.einsum("nij,nkj->nik", Fr, Fr)
    sym = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
    for k, (a, b) in enumerate(sym):
        np.testing.assert_allclose(d[f"f_state[{32 + k}]"], C[:, a, b], rtol=1e-10, atol=1e-12)
    assert C[:, 0, 0].max() > 4.0    # the cell has been sheared (F_r xy up to gamma)
    # the since-reset shear strain drops back at each reset
    h = read_print(tmp_path / "hist.txt")
    jumps = np.nonzero(np.diff(h[:, 1]) > 0)[0] + 1
    assert len(jumps) >= 5
    for k in jumps:
        assert h[k, 2] < 0.2 * h[k - 1, 2]


def test_shear_with_and_without_resets_agree(tmp_path):
    # to gamma = 1 the bonds stay within the ghost cutoff without resets
    steps, dt, gamma = 200, 1e-5, 1.0
    motion = f"variable rate equal {gamma / (steps * dt)}\n" + SHEAR
    run_affine(tmp_path / "on", motion, steps, dt, "fix reset all tlsph/reset up 0.3",
               pair_args="cut_factor 2.0")
    run_affine(tmp_path / "off", motion, steps, dt, "", pair_args="cut_factor 2.0")
    on, off = read_dump(tmp_path / "on/out.dump"), read_dump(tmp_path / "off/out.dump")
    assert on["f_state[24]"].min() >= 2 and off["f_state[24]"].max() == 0
    for c in ["c_e[1]", "c_e[2]", "c_e[4]", "c_e[7]"]:
        np.testing.assert_allclose(on[c], off[c], rtol=1e-6, atol=1e-9)
    # stress history survives the resets: the same von Mises stress within 0.5 %
    np.testing.assert_allclose(on["c_s[7]"], off["c_s[7]"], rtol=5e-3)


def test_rigid_rotation_360_with_reset_every_30_degrees(tmp_path):
    n1, n2, dt, e = 100, 1200, 1e-5, 0.002
    T1, T2 = n1 * dt, n2 * dt
    script = header(box="-3 3 -3 3 -3 3", coeff=STEEL + " skr 2.01") + ZERO + f"""
compute e all tlsph/strain total
compute s all tlsph/stress
variable s equal "{e}*time/{T1}"
variable dx atom "v_s*f_state[1]"
variable vx atom "{e}/{T1}*f_state[1]"
fix m all move variable v_dx v_zero v_zero v_vx v_zero v_zero
timestep {dt}
dump d1 all custom {n1} s1.dump id c_e[*] c_s[*]
dump_modify d1 format float %.15g
run {n1}
undump d1
unfix m
reset_timestep 0
fix keep all store/state 0 x y
variable th equal "2*PI*time/{T2}"
variable om equal "2*PI/{T2}"
variable rx atom "f_keep[1]*cos(v_th)-f_keep[2]*sin(v_th)-f_keep[1]"
variable ry atom "f_keep[1]*sin(v_th)+f_keep[2]*cos(v_th)-f_keep[2]"
variable wx atom "-v_om*(f_keep[1]*sin(v_th)+f_keep[2]*cos(v_th))"
variable wy atom "v_om*(f_keep[1]*cos(v_th)-f_keep[2]*sin(v_th))"
fix m all move variable v_rx v_ry v_zero v_wx v_wy v_zero
fix reset all tlsph/reset every {n2 // 12}
dump d2 all custom {n2} s2.dump id c_e[*] c_s[*] f_state[24]
dump_modify d2 format float %.15g
run {n2}
"""
    lmp(script, tmp_path)
    a, b = read_dump(tmp_path / "s1.dump"), read_dump(tmp_path / "s2.dump")
    assert b["f_state[24]"].min() == 12
    # the rotation adds no strain: the cumulative strain is the pre-stretch, to 1e-6
    for k in range(1, 8):
        assert np.abs(b[f"c_e[{k}]"] - a[f"c_e[{k}]"]).max() < 1e-6, k
    for k in (7, 8):    # von Mises and pressure
        np.testing.assert_allclose(b[f"c_s[{k}]"], a[f"c_s[{k}]"], rtol=1e-3)


# Homogeneous uniaxial compression: every particle's z follows z = lambda(t) Z, x and y are
# free (integrated with their forces: frictionless, inertial lateral flow). Hardening
# H = 1 GPa keeps the plastic wave speed sqrt(H/rho) ~ 360 m/s above the lateral speeds.
COMPRESS = header(box="-6 12 -6 12 -1 11", region="0 6 0 6 0 10", coeff=STEEL +
                  " skr 2.01 strength j2 0.5 1.0 viscosity 0.6 0 hourglass 10",
                  boundary="f f f") + """
variable rate equal 2.0
fix z0 all store/state 0 z
variable dz atom "-v_rate*time*f_z0"
variable vz atom "-v_rate*f_z0"
fix m all move variable NULL NULL v_dz NULL NULL v_vz
fix reset all tlsph/reset up 0.1
timestep 4e-5
compute e all tlsph/strain log total
compute F all tlsph/defgrad total
compute s all tlsph/stress
compute vm all reduce ave c_s[7]
compute ep all reduce ave f_state[12]
variable nr equal f_reset[1]
"""


def test_uniaxial_compression_to_60_percent_height(tmp_path):
    # lambda = 1 - 2/ms t reaches 0.6 after 0.2 ms = 5000 steps
    script = COMPRESS + """
fix p all print 1 "$(step) ${nr} $(c_vm:%.12g) $(c_ep:%.12g)" file hist.txt screen no
run 5000
dump d all custom 1 out.dump id x y z c_e[*] c_F[10] f_state[12]
dump_modify d format float %.15g
run 0
"""
    lmp(script, tmp_path)
    d = read_dump(tmp_path / "out.dump")
    lam = 0.6
    np.testing.assert_allclose(d["z"].max() - d["z"].min(), 10 * lam, rtol=1e-9)
    # cumulative log strain: zz = ln(h/h0), lateral -ln(h/h0)/2 (isochoric plastic flow)
    np.testing.assert_allclose(d["c_e[3]"], np.log(lam), rtol=0.01)
    np.testing.assert_allclose(d["c_e[1]"], -0.5 * np.log(lam), rtol=0.01)
    np.testing.assert_allclose(d["c_e[2]"], -0.5 * np.log(lam), rtol=0.01)
    assert np.abs(d["c_F[10]"] - 1).max() < 5e-3
    # at every reset: no stress jump beyond 0.5 % of sigma_y, plastic strain continuous
    hist = read_print(tmp_path / "hist.txt")
    resets = np.nonzero(np.diff(hist[:, 1]) > 0)[0] + 1
    assert len(resets) >= 3
    dvm = np.abs(np.diff(hist[:, 2]))
    dep = np.diff(hist[:, 3])
    for k in resets:
        assert dvm[k - 1] < 0.005 * 0.5, (k, dvm[k - 1])
        assert 0 <= dep[k - 1] < 5 * np.median(dep[dep > 0])


def test_resets_rank_independent_and_restartable(tmp_path):
    body = COMPRESS + """
fix xyz0 all store/state 0 x y z
fix p all print 50 "$(step) ${nr}" file hist.txt screen no
run 1500
write_restart mid.restart
run 1500
write_dump all custom final.dump id x y z vx vy vz f_state[12] f_state[24] f_xyz0[*] modify format float %.17g
"""
    lmp(body, tmp_path / "np1", np_ranks=1)
    lmp(body, tmp_path / "np2", np_ranks=2)
    h1, h2 = read_print(tmp_path / "np1/hist.txt"), read_print(tmp_path / "np2/hist.txt")
    assert h1[-1, 1] >= 2
    np.testing.assert_array_equal(h1, h2)    # resets at the same steps
    a, b = align(read_dump(tmp_path / "np1/final.dump"), read_dump(tmp_path / "np2/final.dump"),
                 ["f_xyz0[1]", "f_xyz0[2]", "f_xyz0[3]"])
    for c in "xyz":
        assert np.abs(a[c] - b[c]).max() < 1e-9 * 10
    rest = """
read_restart mid.restart
neighbor 0.3 bin
comm_modify vel yes
fix state all tlsph/state
variable rate equal 2.0
fix z0 all store/state 0 z
variable dz atom "-v_rate*time*f_z0"
variable vz atom "-v_rate*f_z0"
fix m all move variable NULL NULL v_dz NULL NULL v_vz
fix reset all tlsph/reset up 0.1
fix xyz0 all store/state 0 x y z
timestep 4e-5
run 1500
write_dump all custom final.dump id x y z vx vy vz f_state[12] f_state[24] modify format float %.17g
"""
    (tmp_path / "np2/final.dump").rename(tmp_path / "np2/final.dump.uninterrupted")
    lmp(rest, tmp_path / "np2", np_ranks=2)
    c = read_dump(tmp_path / "np2/final.dump")
    b = read_dump(tmp_path / "np2/final.dump.uninterrupted")
    for k in ["x", "y", "z", "vx", "vy", "vz", "f_state[12]", "f_state[24]"]:
        scale = max(np.abs(b[k]).max(), 1e-30)
        assert np.abs(c[k] - b[k]).max() <= 1e-12 * scale, k


# Hot steel block (E 9 GPa, four-arm joint parameters: q1 1, Hg 10, up 0.4) upset between
# a held bottom layer and a top layer driven down at 10 m/s, free sides, CFL step. Each
# reset rebuilds the bonds from the compressed configuration: the short reference bonds
# stiffen the viscous hourglass and viscosity terms beyond the explicit limit of the old
# step unless the step follows them (before the fix: energy sum 705 J above the 75 J of
# work after 3000 steps, particles at 711 m/s).
UPSET = header(box="-10 18 -10 18 -1 11", region="0 8 0 8 0 10", coeff="rho0 7.7e-6 E 9 "
               "nu 0.3 skr 2.01 strength j2 0.023 0.002 viscosity 1.0 0 hourglass 10",
               skin=0.4) + """
fix reset all tlsph/reset up 0.4
region rtop block INF INF INF INF 9 INF units box
region rbot block INF INF INF INF INF 1 units box
group top region rtop
group bot region rbot
velocity top set 0 0 -10
fix ht top setforce 0 0 0
fix hb bot setforce 0 0 0
fix int all tlsph/integrate cfl 0.3
compute en all tlsph/energy
variable spd atom sqrt(vx*vx+vy*vy+vz*vz)
compute vmax all reduce max v_spd
variable nr equal f_reset[1]
fix p all print 1 "$(step) $(dt:%.10g) ${nr} $(c_en[6]:%.10g) $(f_ht[3]:%.10g) $(c_vmax:%.6g) $(f_int[3])" &
    file hist.txt screen no
run 3000
"""


def test_upsetting_energy_and_speed_continuous_at_resets(tmp_path):
    lmp(UPSET, tmp_path)
    step, dt, nres, esum, fz, vmax, damped = read_print(tmp_path / "hist.txt").T
    work = np.concatenate([[0.0], np.cumsum(10.0 * fz[1:] * dt[1:])])    # top layer's work
    resets = np.nonzero(np.diff(nres) > 0)[0] + 1
    assert len(resets) >= 2, nres[-1]
    # the damping limit sets the step only after the first reset, and it is then shorter
    # than any step the CFL limit set (fix tlsph/integrate's third value)
    assert set(damped) <= {0.0, 1.0} and damped[:resets[0]].max() == 0.0
    assert damped.sum() > 0 and dt[damped == 1].max() < dt[damped == 0].min(), damped.sum()
    assert vmax.max() < 15.0, vmax.max()    # driven at 10 m/s
    # energy balance: kinetic + internal + dissipated = initial + work, to 5 %
    balance = esum - esum[0] - work
    assert np.abs(balance).max() < 0.05 * work[-1], (np.abs(balance).max(), work[-1])
    # no jump at a reset: 50 steps after it the balance moved by < 1 % of the work
    for k in resets:
        j = min(k + 50, len(step) - 1)
        assert abs(balance[j] - balance[k - 1]) < 0.01 * work[k], (k, balance[j], work[k])


def test_history_by_name_is_the_state_fix_columns(tmp_path):
    # compute tlsph/history gives fix tlsph/state's columns by name: every name, in the
    # table's order, is the whole per-atom array of the fix (40 columns) after a shear
    # with plastic flow and resets; a subset comes in the order it is given
    names = ("x0 vol0 volinit sdev plastic_strain plastic_strain_rate partners ftot resets "
             "temperature broken_bonds hourglass_force phi0 consistency cell failed damage "
             "ftot_lost")
    steps, dt = 400, 1e-5
    motion = f"variable rate equal {2.0 / (steps * dt)}\n" + SHEAR
    extra = (f"compute h all tlsph/history {names}\n"
             "compute hs all tlsph/history resets plastic_strain\n"
             "dump h all custom 400 hist.dump id c_h[*] f_state[*] c_hs[*]\n"
             "dump_modify h format float %.17g\n")
    run_affine(tmp_path, motion, steps, dt, "fix reset all tlsph/reset up 0.3", extra,
               coeff=J2 + " hourglass 1", pair_args="cut_factor 2")
    d = read_dump(tmp_path / "hist.dump")
    assert d["f_state[24]"].max() >= 2 and d["f_state[12]"].max() > 0.5    # resets, flow
    for k in range(1, 41):
        assert np.array_equal(d[f"c_h[{k}]"], d[f"f_state[{k}]"]), k
    assert "f_state[41]" not in d    # the names cover every column
    assert np.array_equal(d["c_hs[1]"], d["f_state[24]"])
    assert np.array_equal(d["c_hs[2]"], d["f_state[12]"])


def test_particles_whose_F_is_not_invertible_at_a_reset_are_flagged(tmp_path):
    # simple shear to gamma 4 with cut_factor 2: at the acute edges of the sheared block
    # particles lose their neighbourhood and reach a reset with det F <= 0, so the
    # deformation since the last reset cannot enter their cumulative F. They are marked
    # (ftot_lost; measured 14 of 343, each with det F_total 0 at the end), the others keep
    # a cumulative F with det F_total 1 (isochoric shear)
    steps, dt, gamma = 800, 1e-5, 4.0
    motion = f"variable rate equal {gamma / (steps * dt)}\n" + SHEAR
    extra = ("compute h all tlsph/history ftot_lost\n"
             f"dump h all custom {steps} h.dump id c_h c_F[10]\n")
    run_affine(tmp_path, motion, steps, dt, "fix reset all tlsph/reset up 0.3", extra,
               pair_args="cut_factor 2")
    d = read_dump(tmp_path / "h.dump")
    lost = d["c_h"] > 0
    assert 0 < lost.sum() < 0.1 * len(lost), lost.sum()
    assert np.all(d["c_F[10]"][lost] < 1e-6), d["c_F[10]"][lost]
    fine = d["c_F[10]"] > 1e-6
    assert fine.sum() > 0.8 * len(lost) and np.abs(d["c_F[10]"][fine] - 1).max() < 0.02
