"""fix tlsph/die oracles: a block resting on a die, rebound without energy loss
or tunnelling, sliding and sticking on an inclined die, die reaction = minus the contact
forces, ASCII = binary STL, 1 vs 2 MPI ranks, prescribed motion with stroke, dwell and
retract, restart of the friction history, and the VTP die map read by OVITO.

Units mm, ms, kg, kN, GPa; g = 9.81e-3 mm/ms^2. Contact law (doc/fix_tlsph_die.rst):
f = 16/15 E_c sqrt(R) delta^(3/2) per particle, R = H_p l0 / 2.
"""
import numpy as np
import pytest

import stlgen
from conftest import STEEL, header, lmp, read_dump

G = 9.81e-3
EC = 80.0
RHO = 7.7e-6
SOLID = STEEL + " skr 2.01 viscosity 0.6 0 hourglass 10"


def hertz_overlap(force, R, Ec=EC):
    """Overlap delta at which one particle carries force (inverse of the contact law)."""
    return (force / (16.0 / 15.0 * Ec * np.sqrt(R))) ** (2.0 / 3.0)


def test_block_resting_on_flat_die(tmp_path):
    # 5 x 5 x 5 block (l0 = 1 mm, R = 0.5) on a plane given in metres (scale 1000) and
    # 3 mm too low (translate); after settling: reaction = m g, overlap = contact law
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane(half=0.02, n=8, z=-0.003))
    script = header(box="-2 8 -2 8 -2 8", region="0 4 0 4 0 4", coeff=SOLID) + f"""
displace_atoms all move 0.5 0.5 0.5 units box
fix die all tlsph/die plane.stl scale 1000 translate 0 0 3 stiffness {EC} damping 0.5 vtp 10000 map
fix g all gravity {G} vector 0 0 -1
fix int all tlsph/integrate cfl 0.3
variable fn equal -f_die[3]
fix avg all ave/time 1 10000 10000 v_fn
thermo_style custom step f_die[1] f_die[2] f_die[3] f_die[11] f_die[12] f_die[13] f_avg
thermo_modify format float %.15g
thermo 10000
run 10000
write_dump all custom final.dump id z f_die[*] modify format float %.15g
"""
    run = lmp(script, tmp_path)
    th = {k: v[-1] for k, v in run.thermo().items()}
    mg = 125 * RHO * G
    assert th["f_die[3]"] == pytest.approx(-mg, rel=0.01)
    assert abs(th["f_die[1]"]) < 1e-9 * mg and abs(th["f_die[2]"]) < 1e-9 * mg
    d = read_dump(tmp_path / "final.dump")
    bottom = d["z"] < 0.6
    assert bottom.sum() == 25 == th["f_die[11]"]
    assert np.all(d["f_die[4]"][bottom] == 1) and np.all(d["f_die[4]"][~bottom] == 0)
    overlap = 0.5 - d["z"][bottom]
    predicted = hertz_overlap(mg / 25, 0.5)
    assert overlap.mean() == pytest.approx(predicted, rel=0.05)
    assert th["f_die[13]"] == pytest.approx(overlap.max(), rel=1e-6)
    # the block covers the two triangles of one 5 x 5 cell of the 40 x 40 plane
    assert th["f_die[12]"] == pytest.approx(25.0 / 1600.0, rel=1e-12)

    # the VTP map: a surface mesh with per-face pressure, contact flag, max penetration
    from ovito.io import import_file
    data = import_file(str(tmp_path / "map.10000.vtp")).compute()
    mesh = data.surfaces["mesh"]
    assert mesh.faces.count == 128 and mesh.vertices.count == 81
    contact = np.asarray(mesh.faces["Contact"])
    pressure = np.asarray(mesh.faces["Pressure"])
    pen = np.asarray(mesh.faces["MaxPenetration"])
    assert contact.sum() == 2 and np.all(pressure[contact == 0] == 0)
    # pressure x face area summed = normal force averaged over the 10000 steps
    assert (pressure * 12.5).sum() == pytest.approx(th["f_avg"], rel=1e-8)
    assert pen.max() >= overlap.max() and pen.max() < 0.5


def bounce_script(v, steps):
    return header(box="-2 6 -2 6 -2 6", region="0 3 0 3 0 3") + f"""
displace_atoms all move 0 0 0.6 units box
fix die all tlsph/die plane.stl stiffness {EC}
velocity all set 0 0 -{v}
fix int all tlsph/integrate cfl 0.3
compute e all tlsph/energy
variable vz equal vcm(all,z)
variable zmin equal bound(all,zmin)
fix hist all ave/time 1 1 1 f_die[13] v_zmin f_die[11] file hist.txt
thermo_style custom step v_vz c_e[6] f_die[11]
thermo_modify format float %.15g
thermo {steps}
run {steps}
"""


def test_elastic_rebound_conserves_energy(tmp_path):
    # elastic 4 x 4 x 4 block at 5 m/s onto a rigid die, no damping: it leaves the die
    # with its kinetic + elastic energy unchanged
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    run = lmp(bounce_script(5.0, 3000), tmp_path)
    th = run.thermo()
    e0, e1 = th["c_e[6]"][0], th["c_e[6]"][-1]
    assert th["v_vz"][-1] > 4.5 and th["f_die[11]"][-1] == 0    # rebounded, out of contact
    assert abs(e1 - e0) < 0.02 * e0
    hist = np.loadtxt(tmp_path / "hist.txt")
    assert hist[:, 3].max() == 16    # the whole bottom layer touched


def test_no_tunnelling_at_paper_stiffness(tmp_path):
    # 100 m/s impact at E_c = 80 GPa: the overlap stays below the contact distance, every
    # particle centre stays above the die, and the body rebounds
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    run = lmp(bounce_script(100.0, 1000), tmp_path)
    hist = np.loadtxt(tmp_path / "hist.txt")
    assert hist[:, 1].max() < 0.5 * 0.5    # max overlap below half of R
    assert hist[:, 2].min() > 0.25
    assert run.thermo()["v_vz"][-1] > 90.0


def incline_script(stl, alpha, mu, steps=10000, extra=""):
    # a 4 x 4 x 3 block on a plane tilted by alpha about y; s = coordinate down the slope
    c, s = np.cos(np.radians(alpha)), np.sin(np.radians(alpha))
    return header(box="-8 8 -8 8 -8 8", region="0 3 0 3 0 2", coeff=SOLID) + f"""
displace_atoms all move 0 0 0.5 units box
displace_atoms all rotate 0 0 0 0 1 0 {alpha} units box
fix die all tlsph/die {stl} rotate 0 1 0 {alpha} stiffness {EC} damping 0.5 friction {mu}
fix g all gravity {G} vector 0 0 -1
fix int all tlsph/integrate cfl 0.3
variable vs equal "vcm(all,x)*{c} - vcm(all,z)*{s}"
variable xs equal "xcm(all,x)*{c} - xcm(all,z)*{s}"
compute fsum all reduce sum f_die[1] f_die[2] f_die[3] f_die[4]
fix p all print 100 "$(time:%.15g) $(v_vs:%.15g) $(v_xs:%.15g)" file slide.txt screen no
{extra}
thermo_style custom step time f_die[1] f_die[2] f_die[3] c_fsum[1] c_fsum[2] c_fsum[3] f_die[11] c_fsum[4]
thermo_modify format float %.17g
thermo 500
run {steps}
"""


def test_sliding_on_incline_and_reaction_is_minus_contact_forces(tmp_path):
    alpha, mu = 30.0, 0.3
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    run = lmp(incline_script("plane.stl", alpha, mu), tmp_path)
    t, v, _ = np.loadtxt(tmp_path / "slide.txt").T
    late = t > t.max() / 2
    a = np.polyfit(t[late], v[late], 1)[0]
    a_exact = G * (np.sin(np.radians(alpha)) - mu * np.cos(np.radians(alpha)))
    assert a == pytest.approx(a_exact, rel=0.03)
    # oracle 4: the reported reaction is minus the sum of the per-particle contact forces
    th = run.thermo()
    for k in (1, 2, 3):
        scale = np.abs(th["f_die[3]"]).max()
        assert np.abs(th[f"f_die[{k}]"] + th[f"c_fsum[{k}]"]).max() <= 1e-12 * scale
    assert np.all(th["f_die[11]"] == th["c_fsum[4]"]) and th["f_die[11]"][-1] == 16


def test_sticks_when_tan_alpha_below_mu(tmp_path):
    alpha, mu = 20.0, 0.5    # tan 20 deg = 0.36 < 0.5
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    lmp(incline_script("plane.stl", alpha, mu), tmp_path)
    t, v, x = np.loadtxt(tmp_path / "slide.txt").T
    late = t > 0.1
    free = 0.5 * G * np.sin(np.radians(alpha)) * (t[-1] ** 2 - t[late][0] ** 2)
    assert abs(x[-1] - x[late][0]) < 1e-2 * free
    assert np.abs(v[late]).max() < 1e-2 * G * np.sin(np.radians(alpha)) * t[-1]


def test_ascii_and_binary_stl_give_identical_results(tmp_path):
    mesh = stlgen.plane(half=20.0, n=4)    # vertices exactly representable in float32
    out = {}
    for kind, write in (("ascii", stlgen.write_ascii), ("binary", stlgen.write_binary)):
        (tmp_path / kind).mkdir()
        write(tmp_path / kind / f"{kind}.stl", mesh)
        extra = "dump d all custom 2000 f.dump id x y z vx vy vz f_die[*]\n" \
                "dump_modify d format float %.17g"
        lmp(incline_script(f"{kind}.stl", 30.0, 0.3, steps=2000, extra=extra), tmp_path / kind)
        out[kind] = read_dump(tmp_path / kind / "f.dump")
    assert out["ascii"]["f_die[4]"].sum() == 16
    for c in out["ascii"]:
        assert np.array_equal(out["ascii"][c], out["binary"][c]), c


def press_script(steps):
    # a block between a fixed lower die and an upper die driven by a position variable
    return header(box="-2 8 -2 8 -2 8", region="0 5 0 5 0 3", coeff=SOLID) + f"""
displace_atoms all move 0 0 0.5 units box
fix low all tlsph/die low.stl stiffness {EC} damping 0.5 friction 0.3
variable dz equal "-5*time"
fix top all tlsph/die low.stl translate 0 0 4 stiffness {EC} damping 0.5 friction 0.3 move 0 0 v_dz
fix int all tlsph/integrate cfl 0.3
thermo_style custom step time v_dz f_top[3] f_top[6] f_top[9] f_top[10] f_low[3] f_top[11]
thermo_modify format float %.17g
thermo {steps}
run {steps}
write_dump all custom final.dump id x y z vx vy vz f_top[*] f_low[*] modify format float %.17g
"""


def test_one_and_two_ranks_agree(tmp_path):
    res = {}
    for n in (1, 2):
        d = tmp_path / f"np{n}"
        d.mkdir()
        stlgen.write_binary(d / "low.stl", stlgen.plane(half=10.0, n=5))
        run = lmp(press_script(600), d, np_ranks=n)
        res[n] = (run.thermo(), read_dump(d / "final.dump"))
    (t1, d1), (t2, d2) = res[1], res[2]
    assert t1["f_top[3]"][-1] > 1.0    # pressed: the upper die carries load
    assert t1["f_top[6]"][-1] == pytest.approx(t1["v_dz"][-1], rel=1e-12)
    assert t1["f_top[9]"][-1] == pytest.approx(-5.0, rel=1e-9)
    assert t1["f_top[10]"][-1] > 0    # the die did work on the block
    for group in (["x", "y", "z"], ["vx", "vy", "vz"]):
        scale = max(np.abs(d1[c]).max() for c in group)
        for c in group:
            assert np.abs(d1[c] - d2[c]).max() < 1e-9 * scale, c
    for k in ("f_top[3]", "f_low[3]", "f_top[10]"):
        assert t2[k][-1] == pytest.approx(t1[k][-1], rel=1e-9), k


def test_velocity_variable_stroke_dwell_and_retract(tmp_path):
    # commanded velocity (switching between steps of 0.001): down at 10 until t = 0.05,
    # then up at 10 from t = 0.101; the stroke limit 0.3 stops the die at -0.3 (dwell)
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    script = header(box="-1 1 -1 1 -1 1", region="0 0 0 0 0 0", boundary="f f f") + """
variable vz equal "-10*(time<0.0505) + 10*(time>0.1005)"
fix die all tlsph/die plane.stl translate 0 0 -5 stiffness 80 velocity 0 0 v_vz stroke 0.3
fix int all tlsph/integrate
timestep 1e-3
fix p all print 1 "$(time:%.15g) $(f_die[6]:%.15g) $(f_die[9]:%.15g)" file d.txt screen no
run 130
"""
    lmp(script, tmp_path)
    t, dz, vz = np.loadtxt(tmp_path / "d.txt").T
    np.testing.assert_allclose(dz[t <= 0.03 + 1e-9], -10 * t[t <= 0.03 + 1e-9], atol=1e-12)
    dwell = (t >= 0.031) & (t <= 0.1)
    np.testing.assert_allclose(dz[dwell], -0.3, rtol=1e-14)
    assert np.all(vz[dwell] == 0.0)
    # trapezoid rule over the switching step t = 0.1 -> 0.101: that step moves at 5 mm/ms
    up = t >= 0.102
    np.testing.assert_allclose(dz[up], -0.3 + 10 * (t[up] - 0.1005), atol=1e-12)
    assert np.all(vz[up] == pytest.approx(10.0))


def test_restart_keeps_friction_history(tmp_path):
    # a block sticking on a tilted die: the tangential spring forces are per-atom history;
    # a run continued from a restart file (2 ranks) matches the uninterrupted one
    stlgen.write_ascii(tmp_path / "plane.stl", stlgen.plane())
    dump = "write_dump all custom {f} id x y z vx vy vz f_die[*] modify format float %.17g"
    full = incline_script("plane.stl", 20.0, 0.5, steps=1000) + \
        "write_restart mid.restart\nrun 1000\n" + dump.format(f="full.dump") + "\n"
    lmp(full, tmp_path, np_ranks=2)
    rest = f"""
read_restart mid.restart
neighbor 0.3 bin
comm_modify vel yes
fix state all tlsph/state
fix die all tlsph/die plane.stl rotate 0 1 0 20.0 stiffness {EC} damping 0.5 friction 0.5
fix g all gravity {G} vector 0 0 -1
fix int all tlsph/integrate cfl 0.3
run 1000
""" + dump.format(f="rest.dump") + "\n"
    lmp(rest, tmp_path, np_ranks=2)
    a, b = read_dump(tmp_path / "full.dump"), read_dump(tmp_path / "rest.dump")
    assert np.abs(a["f_die[1]"]).max() > 0    # tangential forces are carried
    for group in (["x", "y", "z"], ["vx", "vy", "vz"], ["f_die[1]", "f_die[2]", "f_die[3]"]):
        scale = max(np.abs(a[c]).max() for c in group)
        for c in group:
            assert np.abs(a[c] - b[c]).max() <= 1e-12 * scale, c
    assert np.array_equal(a["f_die[4]"], b["f_die[4]"])
