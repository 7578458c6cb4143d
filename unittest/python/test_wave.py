"""Elastic wave speed oracles for pair_style tlsph (strength elastic, no viscosity).

A steel bar (paper units: mm, ms, kg, GPa; E 210, nu 0.3, rho0 7.7e-6, particle spacing
1 mm) is driven at its x = 0 end: the first three particle layers are moved by fix move with
a prescribed axial velocity that rises smoothly from 0 to v0 = 1 mm/ms over a time t_r,
v(t) = v0 (1 - cos(pi t / t_r)) / 2, and then stays at v0. The rest of the bar is integrated
by fix tlsph/integrate with a fixed step dt = 2e-5 ms (0.12 l0/c0). The arrival time of the
front at two stations is the time at which the mean axial velocity of the station's particle
layer crosses v0/2 (linear interpolation between steps); the speed is the stations'
distance over the difference of their arrival times. Behind the front the particle velocity
equals v0 and the axial Cauchy stress is the impedance value -rho0 c v0.

Which speed applies:
* Laterally confined bar, boundary s p p with a 5 x 5 periodic cross-section: every particle
  of a layer moves alike, the lateral strains are zero (uniaxial strain), so the front travels
  at the dilatational speed c_d = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho0)) = 6059 mm/ms
  exactly for long waves. This is the primary oracle (1 and 2 MPI ranks). The periodic
  width must exceed twice the support radius (2 x 2.01 mm), else a partner and its own
  periodic image would both be inside the support: 5 layers is the smallest valid width.
* Slender free bar, boundary s s s with a 3 x 3 particle cross-section (3 mm wide) and free
  lateral surfaces: for wavelengths much longer than the width (here the ramp spans
  c t_r = 52 mm) the lateral faces are stress free (uniaxial stress), and the front travels at
  the bar speed c_b = sqrt(E / rho0) = 5222 mm/ms (Pochhammer correction ~ (nu pi a/lambda)^2,
  below 1e-3 here). The two speeds differ by 16 %, so each test tells them apart.

A smooth ramp is used instead of a step because the SPH discretisation is dispersive: a step
front spreads (Gibbs overshoot) and its half-level point lags behind c t by a few tenths of a
percent to ~1 %; with a ramp several support radii long the measured speed is within 0.2 % of
the long-wave speed. The tolerance asserted is 2 %.
"""
import numpy as np
import pytest

from conftest import lmp, read_print

RHO0, E, NU = 7.7e-6, 210.0, 0.3
K = E / (3.0 * (1.0 - 2.0 * NU))
G = E / (2.0 * (1.0 + NU))
C_DIL = np.sqrt((K + 4.0 * G / 3.0) / RHO0)          # 6059.1 mm/ms
C_BAR = np.sqrt(E / RHO0)                            # 5222.3 mm/ms
V0 = 1.0                                             # driven end velocity, mm/ms
DT = 2.0e-5                                          # ms


def bar_script(length, width, periodic, t_ramp, x1, x2, nsteps):
    """Input for a bar along x, driven at x <= 2 by fix move, printing station data each step."""
    if periodic:
        boundary, lat = "s p p", f"0 {width} 0 {width}"                 # width layers, periodic
    else:
        boundary, lat = "s s s", f"-0.5 {width - 0.5} -0.5 {width - 0.5}"  # width layers, free
    return f"""
units si
dimension 3
boundary {boundary}
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block -0.5 {length + 0.5} {lat}
create_box 1 box
create_atoms 1 region box
mass 1 {RHO0}
pair_style tlsph
pair_coeff 1 1 rho0 {RHO0} E {E} nu {NU} skr 2.01 strength elastic
fix state all tlsph/state
region drv block INF 2.5 INF INF INF INF
group drv region drv
group bar subtract all drv
region s1 block {x1 - 0.5} {x1 + 0.5} INF INF INF INF
region s2 block {x2 - 0.5} {x2 + 0.5} INF INF INF INF
group s1 region s1
group s2 region s2
variable tr equal {t_ramp}
variable vd equal "{V0}*((time<v_tr)*0.5*(1-cos(PI*time/v_tr))+(time>=v_tr))"
fix mv drv move variable NULL NULL NULL v_vd NULL NULL
fix integ bar tlsph/integrate
timestep {DT}
compute st all tlsph/stress
compute sx1 s1 reduce ave c_st[1]
variable t equal time
variable v1 equal vcm(s1,x)
variable v2 equal vcm(s2,x)
variable vdrv equal vcm(drv,x)
variable sx1 equal c_sx1
fix p all print 1 "${{t}} ${{v1}} ${{v2}} ${{vdrv}} ${{sx1}}" file stations.txt screen no
thermo 500
run {nsteps}
"""


def crossing(t, v, level):
    """First time at which v rises through level, linearly interpolated between steps."""
    k = int(np.argmax(v >= level))
    assert k > 0 and v[k] >= level, "the front never reached the station"
    return t[k - 1] + (level - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1])


def measure(tmp_path, np_ranks=1, **geom):
    run = lmp(bar_script(**geom), tmp_path, np_ranks=np_ranks)
    assert not run.errors()
    assert "WARNING: Pair tlsph" not in run.out
    d = read_print(tmp_path / "stations.txt")
    t, v1, v2, vdrv, sx1 = d.T
    # the driver follows the prescribed ramp and the front has not reached station 2 early
    assert vdrv[-1] == pytest.approx(V0, rel=1e-12)
    assert abs(v2[: len(t) // 4]).max() < 1e-6 * V0
    t1, t2 = crossing(t, v1, 0.5 * V0), crossing(t, v2, 0.5 * V0)
    speed = (geom["x2"] - geom["x1"]) / (t2 - t1)
    # plateau behind the front at station 1: the last fifth of the run
    late = t > t[-1] - 0.2 * (t[-1] - t1)
    return speed, v1[late].mean(), sx1[late].mean()


CONFINED = dict(length=150, width=5, periodic=True, t_ramp=5.0e-3, x1=40, x2=110, nsteps=1300)
FREE = dict(length=200, width=3, periodic=False, t_ramp=1.0e-2, x1=50, x2=150, nsteps=2000)


@pytest.fixture(scope="module")
def confined_np1(tmp_path_factory):
    return measure(tmp_path_factory.mktemp("confined_np1"), **CONFINED)


def test_confined_bar_dilatational_speed(confined_np1):
    speed, vplat, splat = confined_np1
    assert speed == pytest.approx(C_DIL, rel=0.02), (speed, C_DIL)
    assert abs(speed / C_BAR - 1.0) > 0.1      # clearly not the bar speed
    # uniaxial strain: particle velocity v0, axial stress -rho0 c_d v0 (compressive)
    assert vplat == pytest.approx(V0, rel=0.02)
    assert splat == pytest.approx(-RHO0 * C_DIL * V0, rel=0.02), (splat, -RHO0 * C_DIL * V0)


def test_confined_bar_two_ranks_same_speed(tmp_path, confined_np1):
    speed1 = confined_np1[0]
    speed2, _, splat2 = measure(tmp_path, np_ranks=2, **CONFINED)
    assert speed2 == pytest.approx(C_DIL, rel=0.02)
    # same physics on 2 ranks: only the summation order of bond forces differs
    assert speed2 == pytest.approx(speed1, rel=1e-9)
    assert splat2 == pytest.approx(-RHO0 * C_DIL * V0, rel=0.02)


def test_free_slender_bar_speed(tmp_path):
    speed, vplat, splat = measure(tmp_path, **FREE)
    assert speed == pytest.approx(C_BAR, rel=0.02), (speed, C_BAR)
    assert abs(speed / C_DIL - 1.0) > 0.1      # clearly not the dilatational speed
    # uniaxial stress: particle velocity v0, axial stress -rho0 c_b v0 = -sqrt(E rho0) v0
    assert vplat == pytest.approx(V0, rel=0.02)
    assert splat == pytest.approx(-RHO0 * C_BAR * V0, rel=0.02), (splat, -RHO0 * C_BAR * V0)
