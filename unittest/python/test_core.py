"""TLSPH core oracles: patch test, conservation, objectivity, MPI rank-count independence
and restart equivalence (issue oracles 1, 2 and 6)."""
import numpy as np

from conftest import STEEL, align, header, lmp, read_dump

FULL = STEEL + " skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0.0 hourglass 10"
A = np.array([[1.02, 0.01, -0.03], [-0.02, 0.99, 0.015], [0.01, 0.02, 1.01]])
ROT = np.array([[0.0, -0.8, 0.6], [0.8, 0.36, 0.48], [-0.6, 0.48, 0.64]])    # a rotation


def affine_script(M):
    # positions x = M X from the reference positions stored by the state fix
    v = [f"variable x{k} atom " + "+".join(f"({M[k][c]})*f_state[{c + 1}]" for c in range(3))
         for k in range(3)]
    return "\n".join(v) + "\nset group all x v_x0 y v_x1 z v_x2\n"


def test_patch_affine_field_gives_exact_F(tmp_path):
    # a stretch plus rotation: the kernel-corrected F is exact for every particle
    M = ROT @ A
    script = header(box="0 8 0 8 0 8") + """
compute F all tlsph/defgrad
run 0
""" + affine_script(M) + """
dump d all custom 1 f.dump id c_F[*]
dump_modify d format float %.17g
run 0
"""
    lmp(script, tmp_path)
    d = read_dump(tmp_path / "f.dump")
    F = np.stack([d[f"c_F[{k + 1}]"] for k in range(9)], axis=1)
    assert len(F) == 729
    assert np.abs(F - M.ravel()).max() < 1e-10
    assert np.abs(d["c_F[10]"] - np.linalg.det(M)).max() < 1e-10


def test_linear_momentum_conserved_to_roundoff(tmp_path):
    # a block hit on one side, all effects on: total momentum stays at its initial value
    script = header(box="0 8 0 8 0 8", coeff=FULL) + """
velocity all set 0 0 0
region hit block INF 1.5 INF INF INF INF
group hit region hit
velocity hit set 20 5 -3
fix int all tlsph/integrate
timestep 2e-5
variable px equal "mass(all)*vcm(all,x)"
variable py equal "mass(all)*vcm(all,y)"
variable pz equal "mass(all)*vcm(all,z)"
fix p all print 20 "${px} ${py} ${pz}" file p.txt screen no
thermo_modify format float %.17g
run 400
"""
    lmp(script, tmp_path)
    p = np.loadtxt(tmp_path / "p.txt", comments="#")
    scale = np.abs(p[0]).max()
    assert np.abs(p - p[0]).max() < 1e-12 * scale


def test_spinning_body_keeps_angular_momentum(tmp_path):
    # a free body spinning about an off-axis direction: 1000 steps, |L| drift < 1e-8
    script = header(box="0 8 0 6 0 5", coeff=FULL) + """
velocity all ramp vy -30 30 x 0 8 sum no
velocity all ramp vx 30 -30 y 0 6 sum yes
fix int all tlsph/integrate
timestep 1e-5
variable lx equal angmom(all,x)
variable ly equal angmom(all,y)
variable lz equal angmom(all,z)
fix p all print 50 "${lx} ${ly} ${lz}" file l.txt screen no
run 1000
"""
    lmp(script, tmp_path)
    L = np.loadtxt(tmp_path / "l.txt", comments="#")
    norm = np.linalg.norm(L[0])
    assert norm > 0
    assert np.linalg.norm(L - L[0], axis=1).max() < 1e-8 * norm


def prescribed_motion(rate_script, steps, dt):
    return f"""
{rate_script}
timestep {dt}
run {steps}
"""


def test_objectivity_rigid_rotation_keeps_invariants(tmp_path):
    # stretch a block elastically by 0.2 % along x with a prescribed affine motion, then
    # rotate it rigidly by 90 degrees about z: the stress rotates with the body
    n1, n2, dt = 200, 400, 1e-5
    T1, T2 = n1 * dt, n2 * dt
    e = 0.002
    script = header(box="-3 3 -3 3 -3 3", region="-3 3 -3 3 -3 3",
                    coeff=STEEL + " skr 2.01") + f"""
compute s all tlsph/stress
variable s equal "{e}*time/{T1}"
variable sd equal "{e}/{T1}"
variable dx atom "v_s*f_state[1]"
variable vx atom "v_sd*f_state[1]"
variable zero atom 0.0
fix m all move variable v_dx v_zero v_zero v_vx v_zero v_zero
timestep {dt}
dump d1 all custom {n1} s1.dump id x y z c_s[*]
dump_modify d1 format float %.17g
run {n1}
undump d1
unfix m
reset_timestep 0
variable th equal "PI/2*time/{T2}"
variable om equal "PI/2/{T2}"
fix keep all store/state 0 x y
variable rx atom "f_keep[1]*cos(v_th)-f_keep[2]*sin(v_th)-f_keep[1]"
variable ry atom "f_keep[1]*sin(v_th)+f_keep[2]*cos(v_th)-f_keep[2]"
variable wx atom "-v_om*(f_keep[1]*sin(v_th)+f_keep[2]*cos(v_th))"
variable wy atom "v_om*(f_keep[1]*cos(v_th)-f_keep[2]*sin(v_th))"
fix m all move variable v_rx v_ry v_zero v_wx v_wy v_zero
dump d2 all custom {n2} s2.dump id x y z c_s[*]
dump_modify d2 format float %.17g
run {n2}
"""
    lmp(script, tmp_path)
    s1, s2 = read_dump(tmp_path / "s1.dump"), read_dump(tmp_path / "s2.dump")
    inner = (np.abs(s1["x"]) < 1.5) & (np.abs(s1["y"]) < 1.5) & (np.abs(s1["z"]) < 1.5)
    assert inner.sum() >= 8
    sxx1 = s1["c_s[1]"][inner]
    assert np.all(sxx1 > 0.2)    # pre-stressed in tension along x (E e ~ 0.4 GPa)
    # uniaxial strain: sigma_xx = (K + 4G/3) e, lateral (K - 2G/3) e
    K, G = 210 / (3 * (1 - 0.6)), 210 / 2.6
    np.testing.assert_allclose(sxx1, (K + 4 * G / 3) * e, rtol=2e-3)
    # after the 90 degree turn the tension is along y and the lateral stress along x
    np.testing.assert_allclose(s2["c_s[2]"][inner], sxx1, rtol=1e-3)
    np.testing.assert_allclose(s2["c_s[1]"][inner], s1["c_s[2]"][inner], rtol=1e-3)
    for k in (7, 8):    # von Mises and pressure
        np.testing.assert_allclose(s2[f"c_s[{k}]"][inner], s1[f"c_s[{k}]"][inner], rtol=1e-3)


MPI_SCRIPT = header(box="-1 13 -1 13 -1 13", region="0 8 0 8 0 12", coeff=FULL,
                    boundary="f f f") + """
region top block INF INF INF INF 10.5 INF
region bot block INF INF INF INF INF 0.5
group top region top
group bot region bot
group free subtract all top bot
velocity top set 0 0 -10
velocity bot set 0 0 10
fix mt top move linear 0 0 -10
fix mb bot move linear 0 0 10
fix int free tlsph/integrate
timestep 2e-5
"""


def test_one_and_two_ranks_agree(tmp_path):
    script = MPI_SCRIPT + """
run 200
write_dump all custom final.dump id x y z vx vy vz f_state[1] f_state[2] f_state[3] modify format float %.17g
"""
    lmp(script, tmp_path / "np1", np_ranks=1)
    lmp(script, tmp_path / "np2", np_ranks=2)
    a, b = align(read_dump(tmp_path / "np1/final.dump"), read_dump(tmp_path / "np2/final.dump"),
                 ["f_state[1]", "f_state[2]", "f_state[3]"])
    for c in "xyz":
        assert np.abs(a[c] - b[c]).max() < 1e-9 * 12.0
    # the run did something: the block was squeezed by 2 x 10 m/s x 4 us = 0.08 mm
    assert a["z"].max() - a["z"].min() < 12.0 - 0.07


def test_restart_reproduces_uninterrupted_run(tmp_path):
    full = MPI_SCRIPT + """
run 100
write_restart mid.restart
run 100
write_dump all custom final.dump id x y z vx vy vz f_state[6] f_state[12] modify format float %.17g
"""
    lmp(full, tmp_path, np_ranks=2)
    rest = """
read_restart mid.restart
neighbor 0.3 bin
comm_modify vel yes
fix state all tlsph/state
fix mt top move linear 0 0 -10
fix mb bot move linear 0 0 10
fix int free tlsph/integrate
timestep 2e-5
run 100
write_dump all custom final2.dump id x y z vx vy vz f_state[6] f_state[12] modify format float %.17g
"""
    lmp(rest, tmp_path, np_ranks=2)
    a, b = read_dump(tmp_path / "final.dump"), read_dump(tmp_path / "final2.dump")
    assert a["f_state[12]"].max() > 0    # the run is plastic, so history matters
    for c in ["x", "y", "z", "vx", "vy", "vz", "f_state[6]", "f_state[12]"]:
        scale = max(np.abs(a[c]).max(), 1e-30)
        assert np.abs(a[c] - b[c]).max() <= 1e-12 * scale, c

def test_restart_pair_section_is_read_by_name_and_version(tmp_path):
    """The pair's restart section starts with a magic number and its layout version and
    names every coefficient: a file without them (an older layout) and a file naming a
    coefficient this plugin does not know are refused with the reason, not misread."""
    lmp(MPI_SCRIPT + "run 10\nwrite_restart mid.restart\n", tmp_path)
    data = (tmp_path / "mid.restart").read_bytes()
    magic = (0x544C5348).to_bytes(4, "little")
    assert data.count(magic) == 1 and data.count(b"hg_elastic\0") == 1
    cases = {"old.restart": (data.replace(magic, bytes(4)), "layout version 1"),
             "new.restart": (data.replace(b"hg_elastic\0", b"hg_futures\0"),
                             "coefficient 'hg_futures'")}
    for name, (content, says) in cases.items():
        (tmp_path / name).write_bytes(content)
        r = lmp(f"read_restart ../{name}\n", tmp_path / name.split(".")[0], check=False)
        assert r.rc != 0, r.out[-2000:]
        assert any("Pair tlsph" in e and says in e for e in r.errors()), r.out[-2000:]
    # (that an untouched file reads every coefficient back is the restart test above)



def test_types_with_different_effects_give_the_one_type_result(tmp_path):
    """Effects are chosen per type and each set of effects gets one pass over its types'
    particles. Three types of one steel, the middle one with a failure criterion no bond
    reaches (so it takes another pass and nothing else changes), types 1 and 3 sharing a
    pass: every particle moves as in the one-type block to round-off; a particle visited
    twice would get its forces twice."""
    base = header(box="-1 7 -1 7 -1 10", region="0 5 0 5 0 8", coeff=STEEL + " skr 2.01 strength j2 0.5 0.002") + """
velocity all ramp vz -2 2 z 0 8
fix int all tlsph/integrate cfl 0.3
run 300
dump d all custom 1 out.dump id x y z vx vy vz
dump_modify d format float %.15g
run 0
"""
    lmp(base, tmp_path / "one")
    three = base.replace("create_box 1 box", "create_box 3 box").replace(
        "create_atoms 1 region body", "create_atoms 1 region body\n"
        "region mid block INF INF INF INF 2.5 5.5\nset region mid type 2\n"
        "region top block INF INF INF INF 5.5 INF\nset region top type 3").replace(
        "mass 1 ", "mass * ").replace(
        "pair_coeff 1 1 " + STEEL + " skr 2.01 strength j2 0.5 0.002",
        "pair_coeff * * " + STEEL + " skr 2.01 strength j2 0.5 0.002\n"
        "pair_coeff 2 2 " + STEEL + " skr 2.01 strength j2 0.5 0.002 failure stretch 1e6")
    assert "create_box 3" in three and "failure stretch" in three and "mass * " in three
    lmp(three, tmp_path / "three")
    a, b = read_dump(tmp_path / "one" / "out.dump"), read_dump(tmp_path / "three" / "out.dump")
    assert np.abs(a["vz"]).max() > 0.5    # the block moved
    for col in ("x", "y", "z", "vx", "vy", "vz"):
        np.testing.assert_allclose(b[col], a[col], rtol=0, atol=1e-9 * max(1.0, np.abs(a[col]).max()))
