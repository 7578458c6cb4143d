"""EOS sub-models of pair tlsph against their formulas (the shock EOS against the
Rankine-Hugoniot jump of a linear U_s-u_p Hugoniot): a block compressed or stretched
isotropically to a volume ratio J (an affine field, for which the corrected F is exact on
every particle) has the pressure p(J) of its EOS on every particle, and the pair's
energy is the volumetric energy -integral from 1 to J of p dJ' per initial volume,
integrated here numerically from the formula (not from the plugin's closed form)."""
import numpy as np
import pytest

from conftest import STEEL, header, lmp, read_dump

K = 210.0 / (3.0 * (1.0 - 2.0 * 0.3))
JS = [0.85, 0.95, 0.99, 1.0, 1.02, 1.1]


def polynomial(c0, c1, c2, c3):
    def p(J):
        mu = 1.0 / J - 1.0
        return c0 + c1 * mu + np.where(mu > 0, c2, 0.0) * mu ** 2 + c3 * mu ** 3
    return p


def hugoniot(c0, s, eta):
    # Rankine-Hugoniot: a shock of particle speed u_p moves at U_s = c0 + s u_p and
    # compresses to eta = u_p / U_s; the pressure jump is rho0 U_s u_p
    up = eta * c0 / (1.0 - s * eta)
    return 7.7e-6 * (c0 + s * up) * up


EOS = {
    "log": (lambda J: -K * np.log(J), ""),
    "linear": (lambda J: K * (1.0 - J), ""),
    # MACHDYN's aluminum_strip_pull card (c1 = K, c2 = c3 = 0) and a stiffening polynomial
    # with an initial pressure
    "polynomial 0 175 0 0": (polynomial(0.0, 175.0, 0.0, 0.0), ""),
    "polynomial 0.1 175 300 1000": (polynomial(0.1, 175.0, 300.0, 1000.0), ""),
    "none": (lambda J: 0.0 * J, ""),
    # steel's shock Hugoniot (c0 4570 m/s, s 1.49; Gamma acts only with heating)
    "shock 4570 1.49 2.17": (lambda J: hugoniot(4570.0, 1.49, 1.0 - J), ""),
}


def stored_energy(p, J):
    # -integral from 1 to J of p, Simpson's rule on 2001 points
    x = np.linspace(1.0, J, 2001)
    y = p(x)
    h = (J - 1.0) / 2000
    return -h / 3 * (y[0] + y[-1] + 4 * y[1:-1:2].sum() + 2 * y[2:-1:2].sum())


@pytest.mark.parametrize("eos", list(EOS))
def test_pressure_and_energy_at_a_volume_ratio(tmp_path, eos):
    p_exact, _ = EOS[eos]
    script = header(box="0 6 0 6 0 6", coeff=f"{STEEL} skr 2.01 eos {eos}") + """
compute s all tlsph/stress
compute e all pe/atom
thermo_style custom step pe
run 0
"""
    for k, J in enumerate(JS):
        lam = J ** (1.0 / 3.0)
        script += f"""
variable x0 atom {lam!r}*f_state[1]
variable x1 atom {lam!r}*f_state[2]
variable x2 atom {lam!r}*f_state[3]
set group all x v_x0 y v_x1 z v_x2
dump d{k} all custom 1 j{k}.dump id c_s[8] c_s[7] c_e
dump_modify d{k} format float %.17g
run 0
undump d{k}
"""
    lmp(script, tmp_path)
    for k, J in enumerate(JS):
        d = read_dump(tmp_path / f"j{k}.dump")
        assert len(d["id"]) == 343
        p = p_exact(J)
        assert np.abs(d["c_s[8]"] - p).max() <= 1e-9 * max(abs(p), K), (J, p, d["c_s[8]"][:3])
        assert np.abs(d["c_s[7]"]).max() < 1e-9 * K    # no deviator
        W = stored_energy(p_exact, J)    # V0 = 1 per particle
        assert np.abs(d["c_e"] - W).max() <= 1e-8 * K * max(abs(J - 1.0), 1e-3) ** 2 + 1e-12, \
            (J, W, d["c_e"][:3])


def test_the_polynomial_stiffness_at_rest_sets_the_time_step(tmp_path):
    # the step limit's wave speed is sqrt((K0 + 4G/3) / rho0), K0 = c1 for the polynomial
    G = 210.0 / (2.0 * 1.3)
    dt = {}
    for name, eos in (("log", "log"), ("c1=K", f"polynomial 0 {K!r} 0 0"),
                      ("c1=4K", f"polynomial 0 {4 * K!r} 0 0"), ("none", "none")):
        script = header(box="0 6 0 6 0 6", coeff=f"{STEEL} skr 2.01 eos {eos}") + """
fix int all tlsph/integrate cfl 0.3
thermo_style custom step dt
thermo_modify format float %.17g
run 1
"""
        run = lmp(script, tmp_path / name.replace("=", ""))
        lines = (tmp_path / name.replace("=", "") / "log.lammps").read_text().splitlines()
        k = max(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "Dt"])
        dt[name] = float(lines[k + 2].split()[1])
    assert dt["c1=K"] == pytest.approx(dt["log"], rel=1e-12)
    expect = np.sqrt((K + 4 * G / 3) / (4 * K + 4 * G / 3))
    assert dt["c1=4K"] / dt["log"] == pytest.approx(expect, rel=1e-9)
    # no EOS: the shear wave speed's share only
    assert dt["none"] / dt["log"] == pytest.approx(np.sqrt((K + 4 * G / 3) / (4 * G / 3)), rel=1e-9)
