"""Bad input stops with a LAMMPS error line naming the style and the offending argument,
a non-zero exit status and no signal."""
import pytest

from conftest import STEEL, lmp

BASE = """
units si
boundary s s s
atom_style atomic
{map}
{newton}
{commvel}
lattice sc 1.0
region box block 0 4 0 4 0 4
create_box 1 box
create_atoms 1 box
{mass}
pair_style tlsph {pstyle}
pair_coeff {coeff}
{state}
{integ}
{reset}
run 0
"""
GOOD = dict(map="atom_modify map array", newton="", commvel="comm_modify vel yes",
            mass="mass 1 7.7e-6", pstyle="", coeff=f"1 1 {STEEL}",
            state="fix state all tlsph/state", integ="fix int all tlsph/integrate", reset="")

CASES = [
    # (name, changes, words the error line must contain)
    ("no_E", dict(coeff="1 1 rho0 7.7e-6 nu 0.3"), ["tlsph", "rho0, E and nu"]),
    ("E_zero", dict(coeff="1 1 rho0 7.7e-6 E 0 nu 0.3"), ["tlsph", "E must be > 0"]),
    ("nu_half", dict(coeff="1 1 rho0 7.7e-6 E 210 nu 0.5"), ["tlsph", "nu must be in"]),
    ("rho_neg", dict(coeff="1 1 rho0 -1 E 210 nu 0.3"), ["tlsph", "rho0 must be > 0"]),
    ("skr_one", dict(coeff=f"1 1 {STEEL} skr 1.0"), ["tlsph", "skr must be > 1"]),
    ("unknown_kw", dict(coeff=f"1 1 {STEEL} foo 1"), ["tlsph", "'foo'"]),
    ("bad_strength", dict(coeff=f"1 1 {STEEL} strength soft"), ["tlsph", "'soft'"]),
    ("j2_missing", dict(coeff=f"1 1 {STEEL} strength j2 0.5"), ["tlsph", "strength j2 H"]),
    ("j2_sigma", dict(coeff=f"1 1 {STEEL} strength j2 -0.5 0.1"), ["tlsph", "sigma_y"]),
    ("bad_eos", dict(coeff=f"1 1 {STEEL} eos ideal"), ["tlsph", "'ideal'"]),
    ("hg_neg", dict(coeff=f"1 1 {STEEL} hourglass -1"), ["tlsph", "Hg must be >= 0"]),
    ("visc_neg", dict(coeff=f"1 1 {STEEL} viscosity -0.1 0"), ["tlsph", "q1 and q2"]),
    ("cross_types", dict(coeff=f"1 2 {STEEL}"), ["tlsph"]),
    ("bad_kernel", dict(pstyle="kernel gauss"), ["tlsph", "'gauss'"]),
    ("bad_cutfac", dict(pstyle="cut_factor 0.5"), ["tlsph", "cut_factor"]),
    ("no_map", dict(map=""), ["tlsph", "atom map"]),
    ("newton_off", dict(newton="newton off"), ["tlsph", "newton on"]),
    ("no_ghost_vel", dict(commvel=""), ["tlsph", "comm_modify vel yes"]),
    ("no_state", dict(state=""), ["tlsph", "fix tlsph/state"]),
    ("no_mass", dict(mass=""), ["tlsph", "mass"]),
    ("state_vol", dict(state="fix state all tlsph/state volume -2"), ["tlsph/state", "volume"]),
    ("state_kw", dict(state="fix state all tlsph/state size 2"), ["tlsph/state", "'size'"]),
    ("cfl_big", dict(integ="fix int all tlsph/integrate cfl 2"), ["tlsph/integrate", "cfl"]),
    ("integ_kw", dict(integ="fix int all tlsph/integrate dt 2"), ["tlsph/integrate", "'dt'"]),
    ("periodic_image", dict(map="atom_modify map array\nboundary p p p"), ["tlsph", "periodic image"]),
    ("fail_kind", dict(coeff=f"1 1 {STEEL} failure creep 0.5"), ["tlsph", "'creep'"]),
    ("fail_value", dict(coeff=f"1 1 {STEEL} failure stretch 0"), ["tlsph", "failure stretch"]),
    ("heat_beta", dict(coeff=f"1 1 {STEEL} strength j2 0.5 0 heating 2 460"), ["tlsph", "beta"]),
    ("reset_up", dict(reset="fix r all tlsph/reset up 0"), ["tlsph/reset", "up must be > 0"]),
    ("reset_len", dict(reset="fix r all tlsph/reset length -1"), ["tlsph/reset", "length"]),
    ("reset_none", dict(reset="fix r all tlsph/reset scope all"), ["tlsph/reset", "trigger"]),
    ("reset_both", dict(reset="fix r all tlsph/reset up 0.3 length 0.5"), ["tlsph/reset", "either"]),
    ("reset_scope", dict(reset="fix r all tlsph/reset up 0.3 scope world"), ["tlsph/reset", "'world'"]),
    ("reset_nostate", dict(state="", reset="fix r all tlsph/reset up 0.3"), ["tlsph"]),
    ("compute_kw", dict(reset="compute c all tlsph/strain cumulative"), ["tlsph/strain", "'cumulative'"]),
    ("compute_both", dict(reset="compute c all tlsph/strain green log"), ["tlsph/strain", "green or log"]),
    ("two_states", dict(state="fix s1 all tlsph/state\nfix s2 all tlsph/state"),
     ["tlsph/state"]),
]


@pytest.mark.parametrize("name,changes,words", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_a_clear_error(tmp_path, name, changes, words):
    script = BASE.format(**{**GOOD, **changes})
    if name == "cross_types":
        script = script.replace("create_box 1 box", "create_box 2 box")
    run = lmp(script, tmp_path, check=False)
    assert 0 < run.rc < 128, f"exit {run.rc}\n{run.out[-2000:]}"
    err = " ".join(run.errors())
    assert err, run.out[-2000:]
    for w in words:
        assert w in err, f"{w!r} not in {err!r}"


def test_good_base_input_runs(tmp_path):
    # the catalogue's base input itself is valid, so each case fails for its own reason
    run = lmp(BASE.format(**GOOD), tmp_path)
    assert not run.errors()
