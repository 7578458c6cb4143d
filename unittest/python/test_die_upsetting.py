"""fix tlsph/die oracle 5: upsetting of a steel cylinder (paper Table 2:
sigma_y 0.5 GPa, H 0.002 GPa) between two flat STL dies, the upper one moving down.

Frictionless: F = sigma(eps) A0 h0 / h, eps = ln(h0 / h). Coulomb friction mu: the slab
estimate F = sigma(eps) A (1 + mu D / (3 h)), A = A0 h0 / h, D = sqrt(4 A / pi); the
cylinder barrels. A0 = particles per layer x l0^2, h = die gap.

Viscosity and hourglass control are off: at 20 m/s artificial viscosity would add about
rho q1 c0 h eps-dot to the flow stress, which is not what these oracles measure.
The frictionless case uses a tall cylinder (h0 = 2 D0): loaded at its centres, the first
particle layer at each die deforms less than the rest (it carries 0.72 of the interior's
stress and stays elastic), which acts like friction and grows with D/h. Loaded at the
particles' surface points (fix tlsph/die surface yes) every layer carries the same stress:
the cylinder stays straight, the force is exact on average, and with friction it follows
the slab estimate.
"""
import sys

import numpy as np
import pytest

import stlgen
from conftest import ROOT, STEEL, lmp, read_dump

sys.path.insert(0, str(ROOT / "bench"))
import upset_convergence as uc    # noqa: E402  the finite-element solution and its scene

L0 = 0.75
SIGMA_Y, H = 0.5, 0.002


def upset(tmp_path, radius, height, mu, stroke, steps, speed=20.0, method="", die="", extra="",
          cols=""):
    tmp_path.mkdir(parents=True, exist_ok=True)
    stlgen.write_binary(tmp_path / "plane.stl", stlgen.plane(half=20.0, n=4))
    script = f"""
units si
atom_style atomic
atom_modify map array
comm_modify vel yes
boundary s s s
lattice sc {L0}
region box block -12 12 -12 12 -1 {height + 1} units box
create_box 1 box
region cyl cylinder z 0 0 {radius} -0.01 {height - L0 + 0.01} units box
create_atoms 1 region cyl
displace_atoms all move 0 0 {L0 / 2} units box
mass 1 {7.7e-6 * L0 ** 3}
pair_style tlsph
pair_coeff 1 1 {STEEL} skr 2.01 strength j2 {SIGMA_Y} {H} {method}
fix state all tlsph/state
fix low all tlsph/die plane.stl stiffness 80 damping 0.5 friction {mu} {die}
fix top all tlsph/die plane.stl translate 0 0 {height} stiffness 80 damping 0.5 friction {mu} {die} &
    velocity 0 0 -{speed} stroke {stroke}
fix int all tlsph/integrate cfl 0.3
variable h equal {height}+f_top[6]
variable F equal f_top[3]
variable Fl equal -f_low[3]
fix avg all ave/time 10 10 100 v_h v_F v_Fl
fix p all print 100 "$(f_avg[1]:%.12g) $(f_avg[2]:%.12g) $(f_avg[3]:%.12g)" file force.txt screen no
compute st all tlsph/stress
{extra}
run {steps}
write_dump all custom final.dump id x y z c_st[3] {cols} modify format float %.15g
"""
    run = lmp(script, tmp_path)
    n = int(next(l.split()[1] for l in run.out.splitlines() if l.startswith("Created")
                 and l.split()[-1] == "atoms"))
    layers = int(round(height / L0))
    h, F, F_low = np.loadtxt(tmp_path / "force.txt")[1:].T
    return dict(A0=n / layers * L0 ** 2, h0=height, h=h, F=F, F_low=F_low,
                dump=read_dump(tmp_path / "final.dump"), layers=layers)


def flow_stress(h0, h):
    return SIGMA_Y + H * np.log(h0 / h)


def bulge(d, layers):
    """Barrelling: largest radius of the middle layers minus that of the end layers."""
    z, r = d["z"], np.hypot(d["x"], d["y"])
    order = np.argsort(z)
    per = len(z) // layers
    rmax = [r[order[k * per:(k + 1) * per]].max() for k in range(layers)]
    return max(rmax[layers // 2 - 1:layers // 2 + 1]) - max(rmax[0], rmax[-1])


def test_frictionless_upsetting_force(tmp_path):
    res = upset(tmp_path, radius=3.0, height=12.0, mu=0.0, stroke=2.6, steps=3500)
    h, F, A0, h0 = res["h"], res["F"], res["A0"], res["h0"]
    assert A0 == pytest.approx(49 * L0 ** 2)    # 49 particles per layer
    flow = (np.log(h0 / h) > 0.03) & (np.log(h0 / h) < 0.2)
    assert flow.sum() >= 20
    exact = flow_stress(h0, h) * A0 * h0 / h
    ratio = F[flow] / exact[flow]
    assert np.abs(ratio - 1).max() < 0.05, ratio
    # nearly quasi-static: both dies carry the same force (elastic waves ring at the start)
    assert np.abs(F[flow] - res["F_low"][flow]).max() < 0.03 * F[flow].max()


def test_viscosity_switch_removes_the_viscous_overstress_of_plastic_flow(tmp_path):
    # the paper's q1 0.6 acts as a shear viscosity in the isochoric plastic flow and puts
    # the force above the exact one (8.0 %); with the volumetric switch the force is as
    # close as without viscosity (3.8 %, the surface-layer error of the test above)
    def worst(method, sub):
        res = upset(tmp_path / sub, radius=3.0, height=12.0, mu=0.0, stroke=2.6, steps=3500,
                    method=method)
        h, F, A0, h0 = res["h"], res["F"], res["A0"], res["h0"]
        flow = (np.log(h0 / h) > 0.03) & (np.log(h0 / h) < 0.2)
        return np.abs(F[flow] / (flow_stress(h0, h[flow]) * A0 * h0 / h[flow]) - 1).max()
    plain = worst("viscosity 0.6 0.0", "plain")
    switched = worst("viscosity 0.6 0.0 switch", "switched")
    assert plain > 0.07, plain
    assert switched < 0.05 and switched < 0.6 * plain, (switched, plain)


def test_friction_raises_force_as_slab_estimate_and_barrels(tmp_path):
    mu = 0.3
    res = {m: upset(tmp_path / f"mu{m}", radius=6.0, height=6.0, mu=m, stroke=1.2, steps=1500)
           for m in (0.0, mu)}
    fr, f0 = res[mu], res[0.0]
    h, F, A0, h0 = fr["h"], fr["F"], fr["A0"], fr["h0"]
    flow = (np.log(h0 / h) > 0.05) & (np.log(h0 / h) < 0.18)
    assert flow.sum() >= 8
    A = A0 * h0 / h
    slab = flow_stress(h0, h) * A * (1 + mu * np.sqrt(4 * A / np.pi) / (3 * h))
    ratio = F[flow] / slab[flow]
    assert np.abs(ratio - 1).max() < 0.15, ratio
    # higher than without friction at the same die gap
    F0 = np.interp(h[flow], f0["h"][::-1], f0["F"][::-1])
    assert np.all(F[flow] > 1.1 * F0), F[flow] / F0
    # the friction cylinder barrels, markedly more than the frictionless one
    b_mu, b_0 = bulge(fr["dump"], fr["layers"]), bulge(f0["dump"], f0["layers"])
    assert b_mu > 0.5 * L0 and b_mu > 1.5 * b_0, (b_mu, b_0)


def layer_means(d, layers, col):
    order = np.argsort(d["z"])
    per = len(order) // layers
    return np.array([d[col][order[k * per:(k + 1) * per]].mean() for k in range(layers)])


def test_surface_load_keeps_the_frictionless_cylinder_a_cylinder(tmp_path):
    # loaded on its first particle layer alone, the billet is not in equilibrium with the
    # die in a homogeneous compression (pair tlsph's forces for a uniform stress put 1.5
    # of the face's load on the first layer and -0.5 on the second): the first layer
    # unloads elastically, sticks to the die, and the cylinder barrels with no friction.
    # Loaded at its surface points (surface yes) the cylinder stays straight and every
    # layer carries the same axial stress.
    res = {s: upset(tmp_path / s, radius=3.0, height=12.0, mu=0.0, stroke=2.6, steps=3500,
                    die=f"surface {s}") for s in ("no", "yes")}
    b = {s: bulge(r["dump"], r["layers"]) for s, r in res.items()}
    szz = {s: layer_means(r["dump"], r["layers"], "c_st[3]") for s, r in res.items()}
    err = {}
    for s, r in res.items():
        h, F, A0, h0 = r["h"], r["F"], r["A0"], r["h0"]
        flow = (np.log(h0 / h) > 0.03) & (np.log(h0 / h) < 0.2)
        err[s] = F[flow] / (flow_stress(h0, h[flow]) * A0 * h0 / h[flow]) - 1
    assert b["no"] > 0.5 * L0 and abs(b["yes"]) < 0.1 * L0, b
    # the lower die is at rest: its first layer against the mid-height layers
    mid = {s: v[len(v) // 2 - 2:len(v) // 2 + 2].mean() for s, v in szz.items()}
    assert szz["no"][0] / mid["no"] < 0.8    # measured 0.72 (the second layer 1.30)
    assert np.abs(szz["yes"] / mid["yes"] - 1).max() < 0.05    # measured 0.976-1.004
    # the force: the first layer's sticking puts it 3.0 % above the exact one on average
    # (measured); at the surface points the mean error is -0.8 % and what is left is the
    # ringing of the sudden 20 m/s start (+-2 % over a period of about 70 us)
    mean = {s: e.mean() for s, e in err.items()}
    assert mean["no"] > 0.02 and abs(mean["yes"]) < 0.015, mean
    assert np.abs(err["yes"]).max() < 0.035, np.abs(err["yes"]).max()


def test_surface_load_with_friction_follows_the_slab_estimate(tmp_path):
    mu = 0.1
    r = upset(tmp_path, radius=6.0, height=6.0, mu=mu, stroke=1.2, steps=1500, die="surface yes")
    h, F, A0, h0 = r["h"], r["F"], r["A0"], r["h0"]
    flow = (np.log(h0 / h) > 0.05) & (np.log(h0 / h) < 0.18)
    A = A0 * h0 / h
    slab = flow_stress(h0, h) * A * (1 + mu * np.sqrt(4 * A / np.pi) / (3 * h))
    ratio = F[flow] / slab[flow]
    assert flow.sum() >= 8 and np.abs(ratio - 1).max() < 0.05, ratio    # measured -0.013 to -0.021


def test_surface_load_with_high_friction_follows_the_finite_element_solution(tmp_path):
    # mu 0.3: the slab estimate is itself 3.8-4.3 % above the axisymmetric rigid-plastic
    # finite-element solution over 10-30 % reduction (bench/upset_reference.py: the
    # interface sticks near the centre, where the slab method takes the friction stress as
    # mu p). Against that solution the force is within 5 % over 10-20 % reduction
    # (measured -2.8 to -2.5 %; against the slab estimate -6.6 to -6.4 %)
    red, fe_ratio = uc.fe_solution(0.3)
    r = upset(tmp_path, radius=6.0, height=6.0, mu=0.3, stroke=1.3, steps=1800, die="surface yes",
              extra="fix reset all tlsph/reset up 0.25")
    h, F, A0, h0 = r["h"], r["F"], r["A0"], r["h0"]
    reduction = 1 - h / h0
    A = A0 * h0 / h
    fe = np.interp(reduction, red, fe_ratio) * flow_stress(h0, h) * A
    window = (reduction >= 0.1) & (reduction <= 0.2)
    ratio = F[window] / fe[window]
    assert window.sum() >= 8 and np.abs(ratio - 1).max() < 0.05, ratio


def test_high_friction_to_half_height_without_resets_follows_the_finite_element_solution(tmp_path):
    # mu 0.3 to 50 % height reduction with the forging settings (bench/upset_convergence.py's
    # scene) and the reference kept: the bonds of the barrelling cylinder stretch to about
    # two supports, so pair_style tlsph cut_factor 3. With resets (up 0.25) the force falls
    # 6-22 % below the solution past 30 % reduction (doc/forming-theory.md); without resets
    # at the default cut_factor 1.5 the run stops near 35 % with bonds past the ghost
    # cutoff. At l0 1 mm (678 particles), measured against the solution at 10, 15, 20, 30,
    # 40, 50 %: -1.9, -2.1, -1.6, +0.6, +4.3, -2.0 %
    r = uc.measure(1.0, 0.3, None, tmp_path, uc.fe_solution(0.3), cut=3.0)
    assert r["max_reduction"] > 0.5, r
    err = np.array(list(r["error"].values()), dtype=float)
    assert np.abs(err).max() < 0.06, r["error"]


def test_half_height_upsetting_with_resets_keeps_volume_force_and_little_dissipation(tmp_path):
    # the forging settings (viscosity with the volumetric switch, hourglass control 1,
    # the volume-consistency penalty, surface loads) through 50 % height reduction with
    # reference resets: the particles' volumes keep filling the space they occupy
    # (compute tlsph/density against the affinely moved neighbourhood: interior median
    # within 2 % of 1, 95th percentile within 5 %; total volume within 1 %), viscosity and
    # hourglass control take less than 5 % of the dies' work, and the force stays within
    # 3 % of the exact sigma A0 h0 / h on average (measured: 3 resets, crowding median
    # 1.0000 and p95 0.003, volume 0.9993, dissipation 0.07 %, force -1.4 % on average;
    # 6200 steps, which end before the die's stroke does)
    sys.path.insert(0, str(ROOT / "examples" / "forging"))
    import forging as fg
    extra = """fix reset all tlsph/reset up 0.2
compute crowd all tlsph/density affine
compute F all tlsph/defgrad total
compute en all tlsph/energy
variable dis equal (c_en[4]+c_en[5])/(f_top[10]+f_low[10]+1e-30)
fix e all print 100 "$(v_dis:%.8g) $(f_reset[1])" file energy.txt screen no"""
    r = upset(tmp_path, radius=2.25, height=9.0, mu=0.0, stroke=4.5, steps=6200,
              method="viscosity 0.6 0.0 switch hourglass 1 consistency 0.3", die="surface yes",
              extra=extra, cols="c_crowd c_F[10]")
    h, F, A0, h0 = r["h"], r["F"], r["A0"], r["h0"]
    assert h[-1] < 0.52 * h0, h[-1]
    dis, nres = np.loadtxt(tmp_path / "energy.txt")[-1]
    d = r["dump"]
    inner = fg.complete_kernel(np.c_[d["x"], d["y"], d["z"]], 2.01 * L0)
    crowd = d["c_crowd"][inner]
    flow = (np.log(h0 / h) > 0.05) & (np.log(h0 / h) < 0.65)    # the die stops at 0.69
    err = F[flow] / (flow_stress(h0, h[flow]) * A0 * h0 / h[flow]) - 1
    print(f"resets {nres:.0f} dissipation {dis:.4f} interior {inner.sum()} crowding median "
          f"{np.median(crowd):.4f} p95 {np.percentile(np.abs(crowd - 1), 95):.4f} volume "
          f"{d['c_F[10]'].mean():.5f} force error mean {err.mean():.4f} max {np.abs(err).max():.4f}")
    assert nres >= 3, nres
    assert inner.sum() > 100, inner.sum()
    assert abs(np.median(crowd) - 1) < 0.02
    assert np.percentile(np.abs(crowd - 1), 95) < 0.05
    assert abs(d["c_F[10]"].mean() - 1) < 0.01
    assert 0 < dis < 0.05, dis
    assert abs(err.mean()) < 0.03, err.mean()
