"""J2 plasticity with linear hardening (strength j2 sigma_y H) of pair_style tlsph: uniaxial
loading of a steel block, paper units (mm, ms, kg, GPa): E 210, nu 0.3, rho0 7.7e-6.

1. Affine (exactly homogeneous) isochoric uniaxial extension or compression. Every particle's
   position and velocity are prescribed by fix move variable (no integrator):
   x = X lam, y = Y / sqrt(lam), z = Z / sqrt(lam), lam = exp(rate t), so that
   F = diag(lam, lam^-1/2, lam^-1/2) exactly, J = 1, and the velocity gradient
   L = diag(1, -1/2, -1/2) rate is constant. The kernel-corrected F and F-dot reproduce an
   affine field exactly at every particle, surface ones included, so every particle sees the
   same history. With no rotation (R = I) the unrotated rate is d = L, and the hypoelastic
   update s += 2G dt dev(d) integrates to the logarithmic strain eps = ln(lam) exactly (d is
   constant). The radial return with the consistent denominator 3G + H is exact for
   proportional loading with linear hardening, so
       elastic (|eps| <= sigma_y / 3G):  sigma_vm = 3G |eps|,  eps_p = 0
       plastic:  eps_p = (|eps| - sigma_y / 3G) / (1 + H / 3G),  sigma_vm = sigma_y + H eps_p,
   with the Cauchy stress sigma_xx = +-2/3 sigma_vm, sigma_yy = sigma_zz = -+1/3 sigma_vm,
   shear 0, pressure 0 (J = 1). Plastic work = V (sigma_y eps_p + H eps_p^2 / 2) and stored
   elastic energy = V sigma_vm^2 / (6G). H = 2 GPa makes the hardening visible (+19 % of the
   yield stress at eps_p = 0.05). These hold to round-off (measured ~1e-15); the assertions use
   1e-9 (energies: plastic work 1e-3, the plugin's rectangle rule over the step).
2. Boundary-driven upsetting: a free 6 x 6 x 24 particle block compressed along z at a true
   strain rate of about 0.2 /ms (40 wave transits over the load) to ln(h0/h) = 0.03: the end
   layers keep a prescribed axial velocity (fix setforce NULL NULL 0), slide freely sideways
   (frictionless ends); the block starts with the matching affine velocity field so no
   loading wave is launched; the lateral faces are free. Near the ends the kernel is
   truncated and the end layers carry less strain, which acts like end friction over a zone
   about one width deep (the interior eps_p ends 45 % (H 0.002) or 19 % (H 2) above the
   homogeneous value ln(h0/h) - sigma/E of the whole block, so that formula is not asserted
   here); the middle third of the height (all its particles, surface ones
   included) is in uniaxial stress and is the interior asserted on, once plastic
   (mean eps_p > 0.005): mean sigma_vm = sigma_y + H mean eps_p within 2 %; uniaxial stress
   (mean sigma_zz = -mean sigma_vm within 2 %); the flow rule, mean eps_p = -ln(mean F_zz)
   - sigma_vm / E within 2 % (eps_p > 0.01); plastic flow keeps the volume: mean J equals the
   elastic dilatation of the uniaxial stress, exp(sigma_zz / 3K), within 1e-4. For the paper's
   steel (sigma_y 0.5, H 0.002) |J - 1| < 1e-3 also holds, but only just: the elastic volume
   change at the yield stress is sigma_y / 3K = 0.95e-3. With H = 2 the stress reaches
   0.565 GPa and J - 1 = -1.08e-3 is the physically right value, so |J - 1| < 1e-3 is not
   asserted for that material.
"""
import numpy as np
import pytest

from conftest import header, lmp, read_print

E, NU, RHO0, SIG_Y = 210.0, 0.3, 7.7e-6, 0.5
G = E / (2.0 * (1.0 + NU))
K = E / (3.0 * (1.0 - 2.0 * NU))
EXACT = 1e-9


def expected_affine(eps, H):
    """(sigma_vm, eps_p) for isochoric uniaxial loading to log strain eps (either sign)."""
    e = np.abs(eps)
    ep = np.maximum(e - SIG_Y / (3.0 * G), 0.0) / (1.0 + H / (3.0 * G))
    svm = np.where(ep > 0.0, SIG_Y + H * ep, 3.0 * G * e)
    return svm, ep


AFFINE_COLS = ["t", "svm_min", "svm_max", "sxx_min", "sxx_max", "syy_min", "syy_max",
               "szz_min", "szz_max", "sxy_max", "sxz_max", "syz_max", "p_max", "ep_min", "ep_max",
               "J_min", "J_max", "e_el", "w_pl"]


def affine_script(rate, H, nsteps, dt=1.0e-4, n=6):
    reduce_cols = "c_st[7] c_st[1] c_st[2] c_st[3] f_state[12] c_F[10]"
    return header(box=f"-0.5 {n - 0.5} -0.5 {n - 0.5} -0.5 {n - 0.5}",
                  coeff=f"rho0 {RHO0} E {E} nu {NU} skr 2.01 strength j2 {SIG_Y} {H}") + f"""
fix X0 all store/state 0 x y z
variable rate equal {rate}
variable lam equal exp(v_rate*time)
variable dx atom f_X0[1]*(v_lam-1)
variable dy atom f_X0[2]*(1/sqrt(v_lam)-1)
variable dz atom f_X0[3]*(1/sqrt(v_lam)-1)
variable vx atom v_rate*f_X0[1]*v_lam
variable vy atom -0.5*v_rate*f_X0[2]/sqrt(v_lam)
variable vz atom -0.5*v_rate*f_X0[3]/sqrt(v_lam)
fix mv all move variable v_dx v_dy v_dz v_vx v_vy v_vz
timestep {dt}
compute st all tlsph/stress
compute F all tlsph/defgrad
compute en all tlsph/energy
compute lo all reduce min {reduce_cols}
compute hi all reduce max {reduce_cols}
variable axy atom abs(c_st[4])
variable axz atom abs(c_st[5])
variable ayz atom abs(c_st[6])
variable pabs atom abs(c_st[8])
compute sh all reduce max v_axy v_axz v_ayz v_pabs
variable t equal time
fix p all print 10 "${{t}} $(c_lo[1]:%.15g) $(c_hi[1]:%.15g) $(c_lo[2]:%.15g) $(c_hi[2]:%.15g) $(c_lo[3]:%.15g) $(c_hi[3]:%.15g) $(c_lo[4]:%.15g) $(c_hi[4]:%.15g) $(c_sh[1]:%.15g) $(c_sh[2]:%.15g) $(c_sh[3]:%.15g) $(c_sh[4]:%.15g) $(c_lo[5]:%.15g) $(c_hi[5]:%.15g) $(c_lo[6]:%.15g) $(c_hi[6]:%.15g) $(c_en[2]:%.15g) $(c_en[3]:%.15g)" file affine.txt screen no
thermo 100
run {nsteps}
"""


def run_affine(path, rate, H, np_ranks=1, nsteps=500, n=6):
    run = lmp(affine_script(rate, H, nsteps, n=n), path, np_ranks=np_ranks)
    assert not run.errors()
    assert "WARNING: Pair tlsph" not in run.out
    d = read_print(path / "affine.txt")
    return {c: d[:, k] for k, c in enumerate(AFFINE_COLS)}, n**3


def check_affine(d, nvol, rate, H):
    eps = rate * d["t"]
    svm, ep = expected_affine(eps, H)
    assert abs(eps[-1]) == pytest.approx(0.05) and ep[-1] > 0.04    # well into plastic flow
    plastic = ep > 0.0
    assert plastic.sum() > 0.8 * len(eps) and (~plastic).sum() >= 2
    sign = np.sign(rate)
    for lo, hi, want in [("svm_min", "svm_max", svm), ("ep_min", "ep_max", ep),
                         ("sxx_min", "sxx_max", sign * 2.0 / 3.0 * svm),
                         ("syy_min", "syy_max", -sign / 3.0 * svm),
                         ("szz_min", "szz_max", -sign / 3.0 * svm)]:
        # every particle alike (homogeneous), equal to the exact value
        np.testing.assert_allclose(d[lo], want, rtol=EXACT, atol=EXACT * SIG_Y, err_msg=lo)
        np.testing.assert_allclose(d[hi], want, rtol=EXACT, atol=EXACT * SIG_Y, err_msg=hi)
    # the constitutive statement itself: on the yield surface sigma_vm = sigma_y + H eps_p
    np.testing.assert_allclose(d["svm_max"][plastic], SIG_Y + H * d["ep_max"][plastic],
                               rtol=0.01)
    np.testing.assert_allclose(d["svm_max"][plastic], SIG_Y + H * d["ep_max"][plastic],
                               rtol=EXACT)
    # isochoric: J = 1, zero pressure, no shear
    assert np.abs(d["J_min"] - 1.0).max() < 1e-12 and np.abs(d["J_max"] - 1.0).max() < 1e-12
    assert d["p_max"].max() < 1e-9 * SIG_Y
    for c in ("sxy_max", "sxz_max", "syz_max"):
        assert d[c].max() < 1e-9 * SIG_Y, c
    # energies of the whole block, volume nvol mm^3
    np.testing.assert_allclose(d["e_el"], nvol * svm**2 / (6.0 * G), rtol=EXACT, atol=1e-20)
    w_pl = nvol * (SIG_Y * ep + 0.5 * H * ep**2)
    np.testing.assert_allclose(d["w_pl"][plastic], w_pl[plastic], rtol=1e-3)
    assert np.all(d["w_pl"][~plastic] == 0.0)


@pytest.mark.parametrize("rate", [1.0, -1.0], ids=["extension", "compression"])
def test_affine_uniaxial_exact(tmp_path, rate):
    H = 2.0
    d, nvol = run_affine(tmp_path, rate, H)
    check_affine(d, nvol, rate, H)


def test_affine_uniaxial_two_ranks(tmp_path):
    H = 2.0
    d, nvol = run_affine(tmp_path, 1.0, H, np_ranks=2, n=8)
    check_affine(d, nvol, 1.0, H)


# --------------------------------------------------------------------------------------------

BLOCK_COLS = ["t", "h", "svm", "ep", "J", "szz", "Fzz", "J_min", "J_max", "ep_min"]


def block_script(H, nx=6, nz=24, rate=0.2, strain=0.03):
    zc, xc = (nz - 1) / 2.0, (nx - 1) / 2.0
    v_end = rate * (nz - 1) / 2.0                                  # mm/ms, each end
    t_end = (nz - 1) * (1.0 - np.exp(-strain)) / (2.0 * v_end)     # ln(h0/h) = strain
    lo, hi = nz // 3, nz - nz // 3                                  # middle third of layers
    return header(box=f"-0.5 {nx - 0.5} -0.5 {nx - 0.5} -0.5 {nz - 0.5}",
                  coeff=f"rho0 {RHO0} E {E} nu {NU} skr 2.01 strength j2 {SIG_Y} {H}") + f"""
region bot block INF INF INF INF INF 0.5
region top block INF INF INF INF {nz - 1.5} INF
group bot region bot
group top region top
group ends union bot top
region core block INF INF INF INF {lo - 0.5} {hi - 0.5}
group core region core
variable vz atom -{rate}*(z-{zc})
variable vx atom {NU * rate}*(x-{xc})
variable vy atom {NU * rate}*(y-{xc})
velocity all set v_vx v_vy v_vz
velocity top set NULL NULL {-v_end}
velocity bot set NULL NULL {v_end}
fix ends ends setforce NULL NULL 0
fix integ all tlsph/integrate cfl 0.5
compute st all tlsph/stress
compute F all tlsph/defgrad
compute m core reduce ave c_st[7] f_state[12] c_F[10] c_st[3] c_F[9]
compute lo core reduce min c_F[10] f_state[12]
compute hi core reduce max c_F[10]
variable t equal f_integ[2]
variable h equal xcm(top,z)-xcm(bot,z)
fix p all print 20 "${{t}} $(v_h:%.15g) $(c_m[1]:%.15g) $(c_m[2]:%.15g) $(c_m[3]:%.15g) $(c_m[4]:%.15g) $(c_m[5]:%.15g) $(c_lo[1]:%.15g) $(c_hi:%.15g) $(c_lo[2]:%.15g)" file block.txt screen no
thermo 1000
fix halt all halt 10 v_t > {t_end} error continue
run 1000000
"""


def run_block(path, H):
    run = lmp(block_script(H), path)
    assert not run.errors()
    assert "WARNING: Pair tlsph" not in run.out
    d = read_print(path / "block.txt")
    return {c: d[:, k] for k, c in enumerate(BLOCK_COLS)}


@pytest.mark.parametrize("H", [0.002, 2.0], ids=["paper_steel", "hardening_H2"])
def test_block_upsetting_interior(tmp_path, H):
    d = run_block(tmp_path, H)
    strain = np.log(d["h"][0] / d["h"])
    assert strain[-1] == pytest.approx(0.03, abs=1e-3)
    plastic = d["ep"] > 0.005
    assert plastic.sum() > 0.6 * len(strain)
    assert d["ep_min"][-1] > 0.02                     # every interior particle is yielding
    svm, ep, szz, J = d["svm"][plastic], d["ep"][plastic], d["szz"][plastic], d["J"][plastic]
    # on the yield surface, on average over the interior
    np.testing.assert_allclose(svm, SIG_Y + H * ep, rtol=0.02)
    # uniaxial compression: the axial stress is the whole von Mises stress
    np.testing.assert_allclose(-szz, svm, rtol=0.02)
    # flow rule: axial log strain = elastic sigma/E + plastic eps_p
    flow = d["ep"] > 0.01
    np.testing.assert_allclose(d["ep"][flow],
                               -np.log(d["Fzz"][flow]) - d["svm"][flow] / E, rtol=0.02)
    # plastic flow is isochoric: the only volume change is the elastic one of the stress
    np.testing.assert_allclose(J, np.exp(szz / (3.0 * K)), rtol=0, atol=1e-4)
    assert np.all(J < 1.0)                             # compressed
    if H < 0.1:
        # paper steel: sigma_vm ~ sigma_y, elastic dilatation sigma_y / 3K = 0.95e-3
        assert np.abs(J - 1.0).max() < 1e-3
    # the hardening is there: the stress follows eps_p, not just sigma_y
    if H > 1.0:
        assert svm[-1] - SIG_Y > 0.8 * H * ep[-1] > 0.04
