"""Johnson-Cook strength with strain-rate hardening, thermal softening and plastic heating
under an exactly imposed isochoric uniaxial stretch: flow stress and temperature rise
against the model's own formulas."""
import numpy as np

from conftest import STEEL, header, lmp, read_dump

A, B, N, C, EPS0, T0, TM, M = 0.5, 0.3, 0.3, 0.02, 1.0, 293.0, 1800.0, 1.0
BETA, CP, RHO = 0.9, 460.0, 7.7e-6
RATE, STEPS, DT = 1.0, 5000, 1e-4    # log strain rate 1/ms = 1000/s, to eps 0.5


# the isochoric uniaxial stretch at the log strain rate RATE, imposed on every particle
# (its position at the start stored in fix x0)
STRETCH = f"""
fix x0 all store/state 0 x y z
variable lam equal "exp({RATE}*time)"
variable dx atom "(v_lam-1)*f_x0[1]"
variable dy atom "(1/sqrt(v_lam)-1)*f_x0[2]"
variable dz atom "(1/sqrt(v_lam)-1)*f_x0[3]"
variable vx atom "{RATE}*v_lam*f_x0[1]"
variable vy atom "-0.5*{RATE}/sqrt(v_lam)*f_x0[2]"
variable vz atom "-0.5*{RATE}/sqrt(v_lam)*f_x0[3]"
fix m all move variable v_dx v_dy v_dz v_vx v_vy v_vz
"""


def run(tmp_path, heating):
    coeff = (STEEL + f" skr 2.01 strength johnson_cook {A} {B} {N} {C} {EPS0} {T0} {TM} {M}"
             + (f" heating {BETA} {CP}" if heating else ""))
    script = header(box="0 5 0 5 0 5", coeff=coeff) + STRETCH + f"""
compute s all tlsph/stress
compute en all tlsph/energy
variable wp equal c_en[3]
timestep {DT}
run {STEPS}
print "WP $(v_wp:%.15g)"
dump d all custom 1 out.dump id c_s[7] f_state[12] f_state[13] f_state[25] f_state[4]
dump_modify d format float %.15g
run 0
"""
    r = lmp(script, tmp_path)
    wp = float([l for l in r.out.splitlines() if l.startswith("WP ")][-1].split()[1])
    return read_dump(tmp_path / "out.dump"), wp


def jc(eps, rate, T):
    return (A + B * eps ** N) * (1 + C * np.log(max(rate / EPS0, 1.0))) * \
        (1 - ((T - T0) / (TM - T0)) ** M)


def test_flow_stress_rate_and_thermal_softening(tmp_path):
    hot, wp = run(tmp_path / "hot", True)
    cold, _ = run(tmp_path / "cold", False)
    for d in (hot, cold):
        for svm, e, r, T in zip(d["c_s[7]"], d["f_state[12]"], d["f_state[13]"], d["f_state[25]"]):
            assert abs(svm - jc(e, r, T)) < 0.01 * svm
        # isochoric stretch to ln(lambda) = 0.5: nearly all of it plastic
        np.testing.assert_allclose(d["f_state[12]"], 0.5 - d["c_s[7]"] / (3 * 210 / 2.6), rtol=0.01)
        np.testing.assert_allclose(d["f_state[13]"], RATE, rtol=0.01)    # plastic strain rate
    np.testing.assert_array_equal(cold["f_state[25]"], T0)    # no heating asked: T stays T0
    # plastic heating: T - T0 = beta w_p / (rho cp), w_p the plastic work per volume
    vol = hot["f_state[4]"].sum()
    dT = hot["f_state[25]"] - T0
    np.testing.assert_allclose(dT.mean(), BETA * wp / vol / (RHO * CP), rtol=0.01)
    assert dT.min() > 50    # tens of kelvin per unit strain for steel
    assert np.all(hot["c_s[7]"] < cold["c_s[7]"])    # thermal softening acts
