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


STRETCH = """
units si
boundary {bnd}
atom_style atomic
atom_modify map array
comm_modify vel yes
lattice sc 1.0
region box block 0 4 0 4 0 8
create_box 1 box
create_atoms 1 box
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 {steel}
fix state all tlsph/state
timestep 1e-5
region upper block INF INF INF INF 4 INF
group upper region upper
group lower subtract all upper
fix int lower tlsph/integrate
fix pull upper move linear 0 0 {v} units box
run 1000
"""


def test_bonds_past_the_ghost_cutoff_are_named_with_their_length(tmp_path):
    # the top half pulled away at 20 km/s (four times the sound speed): the bonds across the
    # cut stretch past cut_factor 1.5 x support radius; the error names the longest bond's
    # atoms and its length against the support radius, so a stretched bond is told from a
    # lost atom
    run = lmp(STRETCH.format(bnd="s s s", steel=STEEL, v=2.0e4), tmp_path, check=False)
    assert 0 < run.rc < 128, run.out[-2000:]
    err = " ".join(run.errors())
    assert "beyond the ghost cutoff" in err and "the longest bond, of atoms" in err, err
    assert "x its support radius" in err and "have left the box" not in err, err
    ratio = float(err.split(" x its support radius")[0].split(" is ")[-1])
    ref = float(err.split(" x in the reference")[0].split("(")[-1])
    assert 1.5 < ratio < 2.5 and ref < 1.0, (ratio, ref)    # measured 1.59 and 0.995


def test_partners_lost_through_a_fixed_boundary_are_named_as_lost(tmp_path):
    # through a fixed boundary atoms leave the box: the error says how many, so that the
    # missing partners are not taken for stretched bonds
    run = lmp(STRETCH.format(bnd="s s f", steel=STEEL, v=500.0)
              .replace("region box block 0 4 0 4 0 8", "region box block 0 4 0 4 -0.5 8.5")
              .replace("create_atoms 1 box", "create_atoms 1 region box"), tmp_path, check=False)
    assert 0 < run.rc < 128, run.out[-2000:]
    err = " ".join(run.errors())
    assert "25 atoms have left the box" in err and "longest bond" not in err, err
