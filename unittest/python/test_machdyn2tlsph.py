"""tools/machdyn2tlsph: MACHDYN TLSPH inputs translated for the plugin.

1. LAMMPS's own example examples/PACKAGES/machdyn/aluminum_strip_pull (2d, polynomial EOS,
   Johnson-Cook strength, plastic-strain failure, smd/setvel with a velocity ramp,
   smd/adjust_dt) from the LAMMPS source tree is translated and the translation runs on the
   plugin (shortened); without --drop-output the translation stops at its first output
   compute without an equivalent, naming the line.
2. A small block under compression between its end layers (*COMMON,
   *STRENGTH_LINEAR_PLASTIC, *EOS_LINEAR, smd/setvel, smd/adjust_dt) written here runs in
   MACHDYN and, translated, on the plugin, in the same LAMMPS binary; the reaction force,
   its history, the maximum plastic strain and the lateral extent at mid-height after
   0.4 mm of end travel must agree within 1 % (measured: force 6e-4, history RMS 4.7e-3
   of the peak, max plastic strain 1.3e-3, lateral extent 4e-5, bulge 9e-4). Why 1 %: with q1 = Hg = 0 the two codes
   solve the same discrete equations except for the half-step shift of the stress update
   during the elastic ringing and the radial-return denominator 3G + H vs 3G (1e-5),
   doc/machdyn-comparison.md, where the 6000-step version of this scene agrees to 2e-5 in
   the flow force and to 8.4e-3 in the ringing peak; with smd/adjust_dt both steps are
   adaptive (MACHDYN's from its effective wave speed), so the histories are compared at
   equal end travel, interpolated.
3. Cards and commands without an equivalent stop the tool with a message naming the line.
4. STL dies (smd/wall_surface + smd/tri_surface + smd/move_tri_surf) and smd/hertz become
   fix tlsph/die and fix tlsph/selfcontact, and the translation runs on the plugin: the
   upper die moves as MACHDYN's would and the billet loads both dies. (MACHDYN's moving
   STL die does not load a billet, doc/machdyn-forging.md, so there is nothing to compare.)
"""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, lmp, read_dump, read_print

TOOL = ROOT / "tools" / "machdyn2tlsph"


sys.path.insert(0, str(ROOT / "examples" / "machdyn-examples"))
from compare import debian_src  # noqa: E402  (the unpacked Debian LAMMPS source tree)


def translate(src, tmp_path, *args, check=True):
    """Run the tool on the text src; return (returncode, output text, stderr)."""
    tmp_path = Path(tmp_path)
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "in.machdyn").write_text(src)
    out = tmp_path / "in.tlsph"
    if out.exists():
        out.unlink()
    p = subprocess.run([sys.executable, str(TOOL), str(tmp_path / "in.machdyn"), "-o", str(out),
                        *args], capture_output=True, text=True, timeout=60)
    if check:
        assert p.returncode == 0, p.stderr
    return p.returncode, (out.read_text() if out.exists() else ""), p.stderr


# ---------------------------------------------------------------------------------------
# 1. LAMMPS's aluminum strip example

def test_aluminum_strip_pull(tmp_path):
    ex = debian_src() / "examples" / "PACKAGES" / "machdyn" / "aluminum_strip_pull" / \
        "in.aluminum_strip_pull"
    if not ex.is_file():
        pytest.skip(f"LAMMPS source example not found: {ex}")
    src = ex.read_text()

    # without --drop-output: its per-atom time-step compute has no equivalent
    rc, _, err = translate(src, tmp_path / "strict", check=False)
    assert rc == 1
    assert "line 104" in err and "smd/tlsph/dt" in err, err

    rc, out, err = translate(src, tmp_path / "plugin", "--drop-output")
    # what the translation must contain
    body = [l for l in out.splitlines() if not l.startswith("#")]
    text = "\n".join(body)
    assert "atom_style atomic" in text and "newton on" in text
    assert "pair_style tlsph kernel spiky" in text
    coeff = next(l for l in body if l.startswith("pair_coeff"))
    assert "skr $(v_h/v_vol_one^(1/2))" in coeff          # diameter / sqrt(area), 2d
    assert "eos polynomial ${eosC0} ${eosC1} ${eosC2} ${eosC3} strength johnson_cook" in coeff
    assert "${eosC4}" not in coeff                          # MACHDYN does not evaluate C4-C6
    assert "failure plastic_strain 1.2" in coeff
    assert "viscosity ${q1} ${q2} hourglass ${hg}" in coeff
    assert "mass 1 $(v_rho*v_vol_one)" in text
    assert "fix tlsph_state tlsph tlsph/state volume $(v_vol_one)" in text
    # the velocity ramp needs fix move, which forbids a changing step: a fixed step
    assert "fix veltop_fix top move variable NULL NULL NULL v_veltop_fix_vx v_vel_up NULL" in text
    assert "timestep $(0.1*v_h/sqrt((v_eosC1+4*v_E/(2*(1+v_nu))/3)/v_rho))" in text
    assert "group integration_fix_free subtract tlsph top bot" in text
    assert "c_velbot_fix_f[2]-c_veltop_fix_f[2]" in text  # smd/setvel's reaction
    assert "f_dtfix" not in text and "smd/" not in text
    # every original command is kept as a comment
    assert out.count("#M> ") >= 30
    assert "dropped" in err

    # run it on the plugin, 300 steps of the 2000
    short = out.replace("run             2000", "run             300")
    assert short != out
    run = lmp(short, tmp_path / "plugin")
    assert not run.errors(), run.errors()
    th = run.thermo()
    assert th["Step"][-1] == 300
    # the step: 0.1 x 2.01 / c0 with c0 = sqrt((C1 + 4G/3)/rho), E 70, nu 0.3
    c0 = np.sqrt((74.2 + 4.0 / 3.0 * 70 / 2.6) / 1.0)
    assert th["Dt"][-1] == pytest.approx(0.1 * 2.01 / c0, rel=1e-7)
    # the strip is being pulled: positive strain, growing
    strain = th["v_strain"]
    assert strain[-1] > 1e-4 and np.all(np.diff(strain) > 0)
    rows = read_print(tmp_path / "plugin" / "stress_strain.dat")
    assert len(rows) == 31 and rows[-1][2] > 0               # tensile stress
    assert (tmp_path / "plugin" / "dump.LAMMPS").is_file()


# ---------------------------------------------------------------------------------------
# 2. compression block: MACHDYN and the translated input side by side

BLOCK = """# steel block 6 x 6 x 12 mm compressed by its two end layers (2 particle layers each)
variable        l0 equal 1.0
variable        h equal 2.01*${l0}
variable        vel equal 5.0
variable        dstop index 0.4
variable        tag index machdyn
units           si
dimension       3
boundary        sm sm sm
atom_style      smd
atom_modify     map array
comm_modify     vel yes
newton          off
neighbor        0.5 bin
neigh_modify    every 10 delay 0 check yes
lattice         sc ${l0} origin 0.5 0.5 0.5
region          box block 0 6 0 6 0 12 units box
create_box      1 box
create_atoms    1 box
group           tlsph type 1
set             group all volume $(v_l0^3)
set             group all smd/mass/density 7.7e-6
set             group all diameter ${h}
pair_style      smd/tlsph
pair_coeff      1 1 *COMMON 7.7e-6 210 0.3 0.0 0.0 0.0 1.0 &
                *STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_LINEAR *END
region          rtop block INF INF INF INF 10 INF units box
region          rbot block INF INF INF INF INF 2 units box
group           top region rtop
group           bot region rbot
fix             veltop top smd/setvel 0 0 -${vel}
fix             velbot bot smd/setvel 0 0 ${vel}
fix             dtfix tlsph smd/adjust_dt 0.1
fix             integrate tlsph smd/integrate_tlsph
compute         p all smd/plastic/strain
compute         epsmax all reduce max c_p
variable        gap0 equal $(xcm(top,z)-xcm(bot,z))
variable        disp equal v_gap0-(xcm(top,z)-xcm(bot,z))
variable        force equal 0.5*(f_veltop[3]-f_velbot[3])
variable        epsmax equal c_epsmax
fix             hist all print 10 "$(f_dtfix) ${disp} ${force} ${epsmax}" file hist.${tag}.dat screen no
fix             stop all halt 10 v_disp > ${dstop} error continue
thermo          200
thermo_style    custom step dt f_dtfix v_disp v_force c_epsmax
run             20000
write_dump      all custom final.${tag}.dump id x y z c_p modify format float %.12g
print           "FINAL $(v_disp:%.10g) $(v_force:%.10g) $(c_epsmax:%.10g)"
"""


def final_values(run):
    line = next(l for l in run.out.splitlines() if l.startswith("FINAL"))
    return [float(v) for v in line.split()[1:]]


def lateral_extent(path):
    """Mean x and y width (centre to centre) of the particles within 1 mm of mid-height."""
    d = read_dump(path)
    zc = 0.5 * (d["z"].max() + d["z"].min())
    m = np.abs(d["z"] - zc) < 1.0
    return 0.5 * (np.ptp(d["x"][m]) + np.ptp(d["y"][m]))


def test_block_compression_machdyn_vs_translated(tmp_path):
    rc, out, err = translate(BLOCK, tmp_path)
    body = "\n".join(l for l in out.splitlines() if not l.startswith("#"))
    # constants in smd/setvel: velocity set + setforce, so the adaptive step stays
    assert "velocity top set 0 0 -${vel} units box" in body
    assert "fix veltop top setforce 0 0 0" in body
    assert "fix integrate tlsph tlsph/integrate cfl $(0.1*(v_h/(v_l0^3)^(1/3)))" in body
    assert "strength j2 0.5 0.002" in body and "eos log" in body
    assert "$(f_integrate[2])" in body

    md = lmp(BLOCK, tmp_path, extra_args=["-var", "tag", "machdyn"])
    tl = lmp(out, tmp_path, extra_args=["-var", "tag", "tlsph"])
    for r in (md, tl):
        assert not r.errors(), r.errors()
    dm, fm, em = final_values(md)
    dt, ft, et = final_values(tl)
    # the scene: both stopped just past 0.4 mm of travel, well into plastic flow
    # (sigma_y A0 = 18 kN)
    for d, f, e in ((dm, fm, em), (dt, ft, et)):
        assert 0.4 < d < 0.405
        assert f > 18.0 and e > 0.05
    # compare at the same travel: the force history interpolated on a common grid
    hm = read_print(tmp_path / "hist.machdyn.dat")
    ht = read_print(tmp_path / "hist.tlsph.dat")
    grid = np.linspace(0.05, 0.4, 36)
    Fm = np.interp(grid, hm[:, 1], hm[:, 2])
    Ft = np.interp(grid, ht[:, 1], ht[:, 2])
    rms = np.sqrt(np.mean((Fm - Ft) ** 2)) / Fm.max()
    f_end = abs(Ft[-1] - Fm[-1]) / Fm[-1]
    e_end = abs(np.interp(0.4, ht[:, 1], ht[:, 3]) / np.interp(0.4, hm[:, 1], hm[:, 3]) - 1)
    wm = lateral_extent(tmp_path / "final.machdyn.dump")
    wt = lateral_extent(tmp_path / "final.tlsph.dump")
    # bulge beyond the initial 5 mm centre-to-centre width, at each code's final travel
    bm, bt = wm - 5.0, wt - 5.0
    print(f"force at 0.4 mm: MACHDYN {Fm[-1]:.5f} plugin {Ft[-1]:.5f} kN (rel {f_end:.2e}); "
          f"history RMS/peak {rms:.2e}; max eps_p rel {e_end:.2e}; "
          f"lateral extent {wm:.6f} / {wt:.6f} mm (rel {abs(wt / wm - 1):.2e}), "
          f"bulge {bm:.5f} / {bt:.5f} mm (rel {abs(bt / bm - 1):.2e})")
    assert bm > 0.02 and bt > 0.02
    assert f_end < 0.01
    assert rms < 0.01
    assert e_end < 0.01
    assert abs(wt / wm - 1) < 0.01
    assert abs(bt / bm - 1) < 0.01     # the bulge itself (0.24 mm)


# ---------------------------------------------------------------------------------------
# 3. refusals

@pytest.mark.parametrize("card, why", [
    ("*EOS_LINEAR *FAILURE_ENERGY_RELEASE_RATE 0.1", "energy-release-rate"),
])
def test_untranslatable_card(tmp_path, card, why):
    src = BLOCK.replace("*EOS_LINEAR *END", card + " *END")
    assert src != BLOCK
    rc, out, err = translate(src, tmp_path, check=False)
    assert rc == 1 and out == ""
    name = card.split()[-2] if "FAILURE" in card else card.split()[0]
    assert f"line 25 (pair_coeff)" in err and f"card {name}" in err and why in err, err
    assert "pair_coeff      1 1 *COMMON" in err               # the command itself


def test_untranslatable_commands(tmp_path):
    for old, new, expect in [
        ("fix             integrate tlsph smd/integrate_tlsph",
         "fix             integrate tlsph smd/integrate_tlsph limit_velocity 1.0", "limit_velocity"),
        ("compute         p all smd/plastic/strain", "compute         p all smd/rho",
         "compute smd/rho: no equivalent"),
        ("pair_style      smd/tlsph", "pair_style      smd/ulsph *DENSITY_SUMMATION",
         "pair style smd/ulsph"),
    ]:
        rc, out, err = translate(BLOCK.replace(old, new), tmp_path, check=False)
        assert rc == 1 and expect in err, err
        assert f"line {BLOCK.splitlines().index(old) + 1}" in err, err


def test_help():
    p = subprocess.run([sys.executable, str(TOOL), "--help"], capture_output=True, text=True)
    assert p.returncode == 0
    assert "machdyn2tlsph" in p.stdout and "-o OUTPUT" in p.stdout and "*FAILURE_ENERGY_RELEASE_RATE" in p.stdout


# ---------------------------------------------------------------------------------------
# 4. dies and particle contact

DIES = """# steel block 4 x 4 x 6 mm between two STL dies, the upper one moving down
units           si
dimension       3
boundary        m m m
atom_style      smd
atom_modify     map array
comm_modify     vel yes
newton          off
neighbor        0.3 bin
neigh_modify    every 5 delay 0 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
lattice         sc 1.0 origin 0.5 0.5 0.5
region          box block -3 7 -3 7 -1 7 units box
create_box      3 box
region          billet block 0 4 0 4 0 6 units box
create_atoms    1 region billet
group           tlsph type 1
set             group tlsph volume 1.0
set             group tlsph smd/mass/density 7.7e-6
set             group tlsph diameter 2.01
set             group tlsph smd/contact/radius 0.5
pair_style      hybrid/overlay smd/tri_surface 1.0 smd/hertz 1.5 smd/tlsph
pair_coeff      1 1 smd/tlsph *COMMON 7.7e-6 210 0.3 0.6 0.0 10.0 1.0 &
                *STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_LINEAR *END
pair_coeff      2* 2* none
pair_coeff      1 1 smd/hertz 40.0
pair_coeff      1 2* smd/tri_surface 80.0
fix             wlower all smd/wall_surface lower.stl 2 65535
fix             wupper all smd/wall_surface upper.stl 3 65536
run             0
group           upper type 3
fix             dtfix tlsph smd/adjust_dt 0.1
fix             integrate tlsph smd/integrate_tlsph
fix             move upper smd/move_tri_surf *LINEAR 0 0 -10.0
thermo          100
thermo_style    custom step dt f_dtfix
run             300
"""


def write_plane(path, z, n=8, lo=-2.0, hi=6.0):
    s = [f"solid {path.stem}"]
    d = (hi - lo) / n
    for i in range(n):
        for j in range(n):
            x0, y0 = lo + i * d, lo + j * d
            for tri in (((x0, y0), (x0 + d, y0), (x0 + d, y0 + d)),
                        ((x0, y0), (x0 + d, y0 + d), (x0, y0 + d))):
                s += ["facet normal 0 0 1", " outer loop"]
                s += [f"  vertex {x} {y} {z}" for x, y in tri]
                s += [" endloop", "endfacet"]
    s.append(f"endsolid {path.stem}")
    path.write_text("\n".join(s) + "\n")


def test_dies_and_contact(tmp_path):
    write_plane(tmp_path / "lower.stl", 0.0)
    write_plane(tmp_path / "upper.stl", 6.0)
    rc, out, err = translate(DIES, tmp_path)
    body = [l for l in out.splitlines() if not l.startswith("#")]
    text = "\n".join(body)
    assert "pair_style hybrid/overlay tlsph kernel spiky" in text
    assert ("fix wupper tlsph tlsph/die upper.stl stiffness 80 hertz 1 radius 0.5 damping 0 "
            "friction 0 velocity v_wupper_vx v_wupper_vy v_wupper_vz") in text
    assert "variable wupper_vz equal -10.0" in text                # smd/move_tri_surf
    assert "fix tlsph_contact tlsph tlsph/selfcontact stiffness 40 hertz 1.5 radius 0.5" in text
    assert "pair_coeff 1 1 none" not in text                       # would unset tlsph's 1 1
    assert "pair_coeff 1 2* none" in text and "fix integrate tlsph tlsph/integrate cfl 0.201" in text
    assert "group upper holds wall types" in err
    assert "thermo_style    custom step dt f_integrate[2]" in out
    out = out.replace("thermo_style    custom step dt f_integrate[2]",
                      "thermo_style    custom step dt f_integrate[2] f_wupper[3] f_wupper[6] f_wlower[3]")
    run = lmp(out, tmp_path)
    assert not run.errors(), run.errors()
    th = run.thermo()
    assert th["Step"][-1] == 300
    t = th["f_integrate[2]"]
    assert np.allclose(th["f_wupper[6]"], -10.0 * t, rtol=1e-6, atol=1e-12)
    assert th["f_wupper[3]"][-1] > 1.0 and th["f_wlower[3]"][-1] < -1.0   # the billet is pressed


# ---------------------------------------------------------------------------------------
# 5. every translated card and option is accepted by the built plugin

@pytest.mark.parametrize("style, cards, expect", [
    ("smd/tlsph *UPDATE_PAIRWISE 0.5",
     "*STRENGTH_LINEAR *EOS_LINEAR *FAILURE_MAX_PAIRWISE_STRAIN 0.3",
     ["strength elastic", "eos log", "failure stretch 0.3", "tlsph/reset up 0.5"]),
    ("smd/tlsph *UPDATE_CONSTANT 0.25",
     "*JOHNSON_COOK 0.3 0.1 0.4 0.01 1.0 298 1700 1.0 *EOS_POLYNOMIAL 0 166 50 10 0 0 0 "
     "*FAILURE_MAX_PLASTIC_STRAIN 0.5 *FAILURE_MAX_PRINCIPAL_STRESS 2.0 "
     "*FAILURE_MAX_PRINCIPAL_STRAIN 0.4 *FAILURE_JOHNSON_COOK 0.05 0.1 -1.5 0.0 1.0",
     ["strength johnson_cook 0.3 0.1 0.4 0.01 1.0 298 1700 1.0", "eos polynomial 0 166 50 10",
      "failure plastic_strain 0.5", "failure principal_stress 2.0",
      "failure principal_strain 0.4", "failure johnson_cook 0.05 0.1 -1.5 0.0 1.0",
      "tlsph/reset length 0.25"]),
    ("smd/tlsph", "*STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_NONE", ["strength j2 0.5 0.002", "eos none"]),
    ("smd/tlsph", "*STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_SHOCK 4570 1.49 2.17",
     ["strength j2 0.5 0.002", "eos shock 4570 1.49 2.17"]),
])
def test_cards_run_on_plugin(tmp_path, style, cards, expect):
    src = BLOCK.replace("pair_style      smd/tlsph", f"pair_style      {style}")
    src = src.replace("*STRENGTH_LINEAR_PLASTIC 0.5 0.002 *EOS_LINEAR *END", cards + " *END")
    src = src.replace("run             20000", "run             50")
    rc, out, err = translate(src, tmp_path)
    for e in expect:
        assert e in out, (e, out)
    run = lmp(out, tmp_path, extra_args=["-var", "tag", "tlsph"])
    assert not run.errors(), run.errors()
    assert "for 50 steps with 432 atoms" in run.out
