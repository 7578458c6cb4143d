"""Material separation (oracle 6): a notched steel bar pulled apart separates at
the notch, with no NaN, damage localised there, and broken bonds that stay broken; the
failure kinds (principal stress, principal strain across resets, Johnson-Cook damage) fail
exactly the particles their definitions name."""
from pathlib import Path

import numpy as np
import pytest

from conftest import lmp, read_dump, read_print

BAR = """
units si
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block -1 6 -1 6 -2 24
create_box 1 box
region bar block 0 4 0 4 0 20
"""

SCRIPT = BAR + """region notch block -1 1.5 -1 6 9.5 10.5
create_atoms 1 region bar
delete_atoms region notch
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 strength j2 0.5 0.5 &
                viscosity 0.6 0 hourglass 10 failure plastic_strain 0.15 failure stretch 0.5
fix state all tlsph/state
fix z0 all store/state 0 z
region top block INF INF INF INF 19.5 INF
region bot block INF INF INF INF INF 0.5
group top region top
group bot region bot
group free subtract all top bot
fix mt top move linear 0 0 20
fix mb bot move linear 0 0 -20
fix int free tlsph/integrate
{reset}
timestep 4e-5
compute d all tlsph/damage
compute ftop top reduce sum fz
fix p all print 10 "$(step) $(c_ftop:%.10g)" file force.txt screen no
run 5000
dump dd all custom 1 out.dump id x y z vx vy vz c_d f_state[12] f_state[26] f_z0
dump_modify dd format float %.15g
run 0
"""


def check_separated(tmp_path):
    d = read_dump(tmp_path / "out.dump")
    f = read_print(tmp_path / "force.txt")
    for c in ["x", "y", "z", "vx", "vy", "vz"]:
        assert np.isfinite(d[c]).all()
    assert len(d["z"]) == 515    # no particle lost
    peak = np.abs(f[:, 1]).max()
    assert peak > 5.0    # about sigma_y x the notched section (2.5 x 4 mm^2) in kN
    # after separation the pulled end carries almost nothing (ringing of the free half)
    assert np.abs(f[-100:, 1]).mean() < 0.1 * peak
    # a gap opened across the notch: no particle between the two halves
    zs = np.sort(d["z"])
    gaps = np.diff(zs)
    k = np.argmax(gaps)
    assert gaps[k] > 2.0
    assert abs(0.5 * (zs[k] + zs[k + 1]) - 10.0) < 4.0
    # damage is localised at the notch (reference position z0 = 10)
    z0, dmg = d["f_z0"], d["c_d"]
    assert (dmg > 0.5).sum() >= 10
    assert np.abs(z0[dmg > 0.5] - 10.0).max() < 3.0
    assert dmg[np.abs(z0 - 10.0) > 5.0].max() == 0.0
    return d


def test_notched_bar_separates_at_the_notch(tmp_path):
    lmp(SCRIPT.replace("{reset}", ""), tmp_path)
    check_separated(tmp_path)


def test_broken_bonds_do_not_heal_at_resets(tmp_path):
    script = SCRIPT.replace("{reset}", "fix reset all tlsph/reset up 0.4")
    lmp(script, tmp_path)
    d = check_separated(tmp_path)
    assert d["f_state[26]"].sum() > 0    # broken-bond tags kept through the resets


def test_separation_on_two_ranks(tmp_path):
    lmp(SCRIPT.replace("{reset}", ""), tmp_path, np_ranks=2)
    check_separated(tmp_path)


# ---- the particle criteria against their definitions: an unnotched bar pulled at both
# ends, every particle's state dumped at every step around the first failure

PULL = BAR + """create_atoms 1 region bar
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 {strength} failure {failure}
fix state all tlsph/state
region top block INF INF INF INF 19.5 INF
region bot block INF INF INF INF INF 0.5
group top region top
group bot region bot
group free subtract all top bot
fix mt top move linear 0 0 {speed}
fix mb bot move linear 0 0 -{speed}
fix int free tlsph/integrate
{extra}
timestep 4e-5
compute s all tlsph/stress
compute F all tlsph/defgrad total
compute h all tlsph/history failed damage plastic_strain broken_bonds
run {quiet}
dump d all custom 1 steps.dump id z c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6] c_F[1] c_F[2] &
    c_F[3] c_F[4] c_F[5] c_F[6] c_F[7] c_F[8] c_F[9] c_h[1] c_h[2] c_h[3] c_h[4]
dump_modify d format float %.17g
run {watched}
"""


def read_steps(path):
    """Every snapshot of a text dump: list of (step, dict column -> array sorted by id)."""
    lines = Path(path).read_text().splitlines()
    out, k = [], 0
    while k < len(lines):
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        data = np.array([[float(v) for v in l.split()] for l in lines[k + 9:k + 9 + n]])
        data = data[np.argsort(data[:, cols.index("id")])]
        out.append((step, {c: data[:, j] for j, c in enumerate(cols)}))
        k += 9 + n
    return out


def stress(d):
    s = np.zeros((len(d["id"]), 3, 3))
    for (a, b), c in zip([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)], range(1, 7)):
        s[:, a, b] = s[:, b, a] = d[f"c_s[{c}]"]
    return s


def green_strain(d):
    F = np.stack([d[f"c_F[{c}]"] for c in range(1, 10)], axis=1).reshape(-1, 3, 3)
    return 0.5 * (np.einsum("nki,nkj->nij", F, F) - np.eye(3))


def first_failure(tmp_path, measure, limit, **kw):
    """The first step with a failed particle; the particles failed there are exactly those
    whose measure (largest principal value) exceeds the limit, and none exceeded it before."""
    args = dict(strength="", speed=1.0, extra="", quiet=150, watched=80) | kw
    lmp(PULL.format(**args), tmp_path)
    steps = read_steps(tmp_path / "steps.dump")
    prev = None
    for step, d in steps:
        value = np.linalg.eigvalsh(measure(d))[:, 2]
        failed = d["c_h[1]"] > 0
        if failed.any():
            assert prev is not None, "failed before the watched steps"
            assert (prev < limit).all(), prev.max()
            assert np.array_equal(failed, value > limit), (value[failed].min(), value[~failed].max())
            return step, d, value
        assert d["c_h[4]"].sum() == 0    # no bond separates before a particle fails
        prev = value
    pytest.fail(f"no particle failed; largest value {prev.max()} against {limit}")


def test_principal_stress_failure_at_the_stress_it_names(tmp_path):
    step, d, s1 = first_failure(tmp_path, stress, 0.2, failure="principal_stress 0.2")
    # the bar's middle third carries about that stress along its axis
    mid = (d["z"] > 7) & (d["z"] < 13)
    szz = stress(d)[mid, 2, 2]
    print("first failure at step", step, "middle axial stress", szz.mean(), szz.min(), szz.max())
    assert 0.8 * 0.2 < szz.mean() <= 0.2


def test_principal_strain_failure_uses_the_strain_since_the_start_across_resets(tmp_path):
    # resets every 20 steps: the strain since the last reset stays far below the limit
    first_failure(tmp_path, green_strain, 1.0e-3, failure="principal_strain 0.001",
                  extra="fix reset all tlsph/reset every 20")


def test_johnson_cook_damage_accumulates_and_fails_at_one(tmp_path):
    # J2 bar with hardening (no necking); D1 0.05, D2 0.1, D3 -1.5: in uniaxial tension
    # (triaxiality 1/3) the failure strain is 0.05 + 0.1 exp(-0.5) = 0.1107
    D1, D2, D3 = 0.05, 0.1, -1.5
    args = dict(strength="strength j2 0.5 0.5 viscosity 0.6 0 hourglass 10", speed=5.0,
                extra="", quiet=2500, watched=300,
                failure=f"johnson_cook {D1} {D2} {D3} 0 1")
    lmp(PULL.format(**args), tmp_path)
    steps = read_steps(tmp_path / "steps.dump")
    # damage is the sum of d(eps_p) / eps_f(triaxiality) step by step
    prev = None
    for step, d in steps:
        s = stress(d)
        sm = np.trace(s, axis1=1, axis2=2) / 3
        dev = s - sm[:, None, None] * np.eye(3)
        svm = np.sqrt(1.5 * np.einsum("nij,nij->n", dev, dev))
        ef = D1 + D2 * np.exp(D3 * np.divide(sm, svm, out=np.zeros_like(sm), where=svm > 0))
        if prev is not None:
            # particles that have not failed and lost no bond this step (the dump's stress
            # is then the stress the criterion saw: bonds separate after the update)
            live = (prev["c_h[1]"] == 0) & (d["c_h[4]"] == prev["c_h[4]"])
            expect = prev["c_h[2]"] + (d["c_h[3]"] - prev["c_h[3]"]) / ef
            assert np.allclose(d["c_h[2]"][live], expect[live], rtol=1e-9, atol=1e-12)
            newly = (d["c_h[1]"] > 0) & live
            assert np.array_equal(newly, live & (d["c_h[2]"] >= 1.0))
        prev = d
    d = steps[0][1]
    # the bar's middle (triaxiality near 1/3): damage is the plastic strain over 0.1107
    middle = (d["z"] > 7) & (d["z"] < 13) & (d["c_h[3]"] > 0.02)
    ratio = d["c_h[2]"][middle] * 0.1107 / d["c_h[3]"][middle]
    # (measured: median 0.999, 0.986-1.114, the edges' particles highest)
    assert middle.sum() > 20 and abs(np.median(ratio) - 1) < 0.02, ratio
    assert np.abs(ratio - 1).max() < 0.15, ratio
    assert any(dd["c_h[1]"].any() for _, dd in steps), "no particle reached damage 1"
