"""Gray, Monaghan & Swift (2001) oscillating plate, 2D (plane strain), pair_style tlsph.

Setup (units si with SI values: m, kg, s, Pa; 2D quantities per unit thickness):
* plate L = 0.2 m long (free length, measured from the clamp edge x = 0), H = 0.02 m thick,
  E = 2 MPa, rho0 = 1000 kg/m^3, nu = 0.3975, strength elastic, no viscosity, no hourglass
  control (none is needed: the run stays stable and smooth without it);
* `lattice sq` with spacing dx = H/12: 12 particles through the thickness, 120 free columns
  with centres at x = (i + 1/2) dx filling 0 <= x <= L, and 4 clamp columns at x < 0 (deeper
  than the 2.01 dx support radius) excluded from the integrator: they keep zero velocity and
  their reference positions, so the root is built in at x = 0 (1488 particles);
* initial velocity of the free part from the first cantilever mode, kL = 1.875:
  v_y = V_f c_s [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q, V_f = 0.05,
  c_s = sqrt(E / (3 (1 - 2 nu) rho0)) (tip speed 2.85 m/s; tip amplitude ~ 0.11 m = 0.55 L, a
  large deflection, as in the paper);
* fix tlsph/integrate cfl 0.5 (dt ~ 1.2e-5 s), 3 periods of plate theory (0.762 s).

Plate theory: omega^2 = E H^2 k^4 / (12 rho0 (1 - nu^2)), omega = 24.73 rad/s, T = 0.2541 s.
The period is measured from the zero crossings of the tip's mean y displacement (5
crossings at T/2 intervals, least-squares slope) and must be within 5 % of T. The period
converges from above with resolution: measured +9.4 % (6 particles through the thickness),
+5.1 % (9), +4.3 % (10), +3.3 % (12) at small amplitude (V_f = 0.01), extrapolating to about
+0.5 % (Timoshenko shear and rotary inertia at L/H = 10); 12 particles keep the test clear of
its 5 % tolerance. The large amplitude shortens the period by a further ~0.2 %.

Energy: with viscosity and hourglass control off, compute tlsph/energy column 6 (kinetic +
elastic + plastic/viscous/hourglass work, the last three zero here) is conserved by the clamp
(zero velocity, no work): over the 3 periods it stays within 1 % of its initial value, which
equals the analytic kinetic energy of the mode, 1/2 rho0 H (V_f c_s)^2 L / 4 (the mode shape
normalised to 1 at the tip has mean square 1/4 over the length).
"""
import numpy as np
import pytest

from conftest import lmp, read_print
from plate_mode import velocity_variables

L, H, E, RHO0, NU = 0.2, 0.02, 2.0e6, 1000.0, 0.3975
VF, KL = 0.05, 1.875
K_WAVE = KL / L
C_S = np.sqrt(E / (3.0 * (1.0 - 2.0 * NU) * RHO0))
OMEGA = np.sqrt(E * H**2 * K_WAVE**4 / (12.0 * RHO0 * (1.0 - NU**2)))
T_THEORY = 2.0 * np.pi / OMEGA                      # 0.2541 s
KE0 = 0.5 * RHO0 * H * (VF * C_S) ** 2 * L / 4.0    # J per m of thickness
NY, NCLAMP, CFL, PERIODS, EVERY = 12, 4, 0.5, 3, 10


def plate_script(t_end):
    dx = H / NY
    nx = int(round(L / dx))
    return f"""
units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {0.3 * dx} bin
lattice sq {dx} origin 0.5 0.5 0.0
region box block {-NCLAMP * dx} {nx * dx} 0 {H} {-dx / 2} {dx / 2} units box
create_box 1 box
create_atoms 1 box
mass 1 {RHO0 * dx * dx}
pair_style tlsph
pair_coeff 1 1 rho0 {RHO0} E {E} nu {NU} skr 2.01 strength elastic
fix state all tlsph/state
region clamp block INF 0 INF INF INF INF units box
group clamp region clamp
group plate subtract all clamp
region tip block {(nx - 1) * dx} INF INF INF INF INF units box
group tip region tip
{velocity_variables(KL, L, VF * C_S)}
velocity plate set 0 v_vy 0
fix integ plate tlsph/integrate cfl {CFL}
compute en all tlsph/energy
variable step equal step
variable t equal f_integ[2]
variable uy equal xcm(tip,y)-{H / 2}
variable etot equal c_en[6]
variable ek equal c_en[1]
variable ee equal c_en[2]
variable ehg equal c_en[5]
fix p all print {EVERY} "${{step}} ${{t}} ${{uy}} ${{etot}} ${{ek}} ${{ee}} ${{ehg}}" file plate.txt screen no
thermo 5000
thermo_style custom step f_integ[1] f_integ[2] c_en[1] c_en[2] c_en[5] c_en[6]
fix halt all halt 100 v_t > {t_end} error continue
run 1000000
"""


def run_plate(path, t_end, np_ranks=1):
    run = lmp(plate_script(t_end), path, np_ranks=np_ranks)
    assert not run.errors()
    assert "WARNING: Pair tlsph" not in run.out
    assert f"{NY} atoms in group tip" in run.out
    assert f"{NY * NCLAMP} atoms in group clamp" in run.out
    d = read_print(path / "plate.txt")
    assert d[-1, 1] > t_end                 # reached the end time (fix halt)
    return d


@pytest.fixture(scope="module")
def plate(tmp_path_factory):
    return run_plate(tmp_path_factory.mktemp("plate"), PERIODS * T_THEORY)


def zero_crossings(t, u):
    s = np.sign(u)
    idx = np.where(s[1:] * s[:-1] < 0)[0]
    return np.array([t[i] - u[i] * (t[i + 1] - t[i]) / (u[i + 1] - u[i]) for i in idx])


def test_period_matches_plate_theory(plate):
    t, uy = plate[:, 1], plate[:, 2]
    tc = zero_crossings(t, uy)
    assert len(tc) == 2 * PERIODS - 1, tc        # clean crossings, no jitter
    half = np.polyfit(np.arange(len(tc)), tc, 1)[0]
    period = 2.0 * half
    assert period == pytest.approx(T_THEORY, rel=0.05), (period, T_THEORY)
    # the crossings are evenly spaced: a steady oscillation, not a decaying/growing one
    assert np.ptp(np.diff(tc)) < 0.01 * half
    # the plate swings both ways by a large amplitude (~0.1 m)
    assert uy.max() > 0.08 and uy.min() < -0.08


def test_total_energy_conserved(plate):
    etot, ek, ee, ehg = plate[:, 3], plate[:, 4], plate[:, 5], plate[:, 6]
    assert etot[0] == pytest.approx(KE0, rel=0.01), (etot[0], KE0)
    assert ek[0] == pytest.approx(etot[0], rel=1e-12)
    np.testing.assert_array_equal(ehg, 0.0)
    drift = np.abs(etot - etot[0]).max() / etot[0]
    assert drift < 0.01, drift
    # energy really is exchanged: at the turning points almost all of it is elastic
    assert ee.max() > 0.9 * etot[0] and ek.min() < 0.1 * etot[0]


def test_two_ranks_follow_the_same_trajectory(plate, tmp_path):
    # a short 2-rank run (1/16 period) against the first rows of the 1-rank run
    d2 = run_plate(tmp_path, 0.0625 * T_THEORY, np_ranks=2)
    n = len(d2)
    np.testing.assert_array_equal(d2[:, 0], plate[:n, 0])
    np.testing.assert_allclose(d2[:, 1], plate[:n, 1], rtol=1e-9)
    np.testing.assert_allclose(d2[:, 2], plate[:n, 2], rtol=1e-7, atol=1e-9 * H)
    np.testing.assert_allclose(d2[:, 3], plate[:n, 3], rtol=1e-9)
