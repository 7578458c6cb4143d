"""Bad-input catalogue: every TLSPH style, every kind of mistake.

Each case is one LAMMPS run of a small valid base input with one change; it must stop
with a non-zero exit status below 128 (no signal, no abort by a crash), an ERROR line
naming the style and the expected words. The cases cover argument counts and types,
nonphysical parameters, contradictory options, missing or malformed STL files and
restart files from another layout version or another LAMMPS version.

An argument of the wrong type (text where a number is expected) goes through the plugin's
one argument parser (src/PLUGIN_TLSPH/tlsph_args.h), whose ERROR line names the style and
the keyword: "<style> <keyword>: expected a number, got 'abc'". Those cases are flagged
number and the summary counts them.

The last test checks the catalogue size (>= 40) and writes build/stability/bad_input.json
with the size and the pass count. test_errors.py holds the first catalogue; this
one adds to it without repeating its cases.
"""
import json
import os
import re
import struct
from pathlib import Path

import pytest

import stlgen
from conftest import BUILD, ROOT, STEEL, lmp

BASE = """
units si
dimension {dim}
boundary {boundary}
atom_style atomic
atom_modify map array
comm_modify vel yes
{pre}
lattice {lattice} 1.0
region box block 0 4 0 4 {zrange}
create_box {ntypes} box
create_atoms 1 box
mass * 7.7e-6
pair_style {pstyle}
pair_coeff {coeff}
{state}
fix int all tlsph/integrate {integ}
{extra}
run {nrun}
"""
GOOD = dict(dim=3, boundary="s s s", pre="", lattice="sc", zrange="0 4", ntypes=1, pstyle="tlsph",
            coeff=f"1 1 {STEEL}", state="fix state all tlsph/state", integ="", extra="",
            nrun=0)

DIE = "fix die all tlsph/die plane.stl stiffness 80 "
SC = "fix sc all tlsph/selfcontact "
ZERO = dict(pstyle="zero 1.5", coeff="* *")    # a scene without pair tlsph
JC = "strength johnson_cook 0.5 0.3 0.3 0.01 1.0 293 1800 1.0"


def plane_ascii():
    return stlgen.ascii_text(stlgen.plane(half=10.0, n=2, z=-0.5))


def facet(*verts):
    return ("  facet normal 0 0 1\n    outer loop\n" +
            "".join(f"      vertex {v}\n" for v in verts) + "    endloop\n  endfacet\n")


GOOD_FACET = facet("0 0 -1", "1 0 -1", "0 1 -1")
STL = {
    "good": plane_ascii(),
    "two_vertices": "solid d\n" + GOOD_FACET + facet("0 0 0", "1 0 0") + "endsolid d\n",
    "four_vertices": "solid d\n" + facet("0 0 0", "1 0 0", "0 1 0", "1 1 0") + "endsolid d\n",
    "nan": "solid d\n" + GOOD_FACET + facet("0 0 0", "nan 0 0", "0 1 0") + "endsolid d\n",
    "inf": "solid d\n" + facet("0 0 0", "1e999 0 0", "0 1 0") + "endsolid d\n",
    "word": "solid d\n" + facet("0 0 0", "1 x 0", "0 1 0") + "endsolid d\n",
    "no_endsolid": "solid d\n" + GOOD_FACET,
    "no_outer_loop": "solid d\n  facet normal 0 0 1\n    vertex 0 0 0\n",
    "degenerate": "solid d\n" + facet("0 0 0", "1 0 0", "2 0 0") +
                  facet("0 0 0", "0 0 0", "0 0 0") + "endsolid d\n",
    "empty_solid": "solid d\nendsolid d\n",
    "empty": "",
    "bin_truncated": stlgen.binary_bytes(stlgen.plane(n=2))[:84 + 50 * 5 + 17],
    "bin_count_high": (stlgen.binary_bytes(stlgen.plane(n=2))[:80] + struct.pack("<I", 1000) +
                       stlgen.binary_bytes(stlgen.plane(n=2))[84:]),
    "bin_nan": (stlgen.binary_bytes(stlgen.plane(n=1))[:84 + 12 + 4] + struct.pack("<f", float("nan")) +
                stlgen.binary_bytes(stlgen.plane(n=1))[84 + 12 + 8:]),
    "bin_zero_facets": b"x" * 80 + struct.pack("<I", 0),
    "garbage": bytes(range(256)) * 3,
    # two facets sharing the edge (1 0 -1)-(0 1 -1), the second wound the other way
    "flipped": "solid d\n" + GOOD_FACET + facet("1 0 -1", "0 1 -1", "1 1 -1") + "endsolid d\n",
}


def case(name, style, changes, words, stl=None, number=False, script=None):
    return dict(name=name, style=style, changes=changes, words=words, stl=stl,
                number=number, script=script)


PAIR = r"pair(_style|_coeff)? tlsph"
CASES = [
    # ---- pair_style tlsph / pair_coeff
    case("ps_kernel_no_value", PAIR, dict(pstyle="tlsph kernel"), ["missing argument"]),
    case("ps_unknown_kw", PAIR, dict(pstyle="tlsph smoothing 2"), ["'smoothing'"]),
    case("ps_cut_factor_text", "pair_style tlsph", dict(pstyle="tlsph cut_factor abc"),
         ["cut_factor: expected a number, got 'abc'"], number=True),
    case("pc_E_text", PAIR, dict(coeff="1 1 rho0 7.7e-6 E stiff nu 0.3"),
         ["E: expected a number, got 'stiff'"], number=True),
    case("pc_j2_text", PAIR,
         dict(coeff=f"1 1 {STEEL} strength j2 0.5 hard"),
         ["strength j2 H: expected a number, got 'hard'"], number=True),
    case("pc_E_infinite", PAIR, dict(coeff="1 1 rho0 7.7e-6 E 1e999 nu 0.3"),
         ["E: expected a finite number, got '1e999'"], number=True),
    case("pc_atoms_twice", PAIR, dict(extra="create_atoms 1 box"),
         ["sit at the same position as another particle", "created twice"]),
    case("pc_empty_group", PAIR, dict(state="group nobody empty\nfix state nobody tlsph/state"),
         ["group 'nobody'", "holds no particle"]),
    case("ps_cut_factor_twice", PAIR, dict(pstyle="tlsph cut_factor 2 cut_factor 3"),
         ["'cut_factor' is given twice"]),
    case("state_volume_twice", "tlsph/state",
         dict(state="fix state all tlsph/state volume 1 volume 2"), ["'volume' is given twice"]),
    case("integ_cfl_twice", "tlsph/integrate", dict(integ="cfl 0.3 cfl 0.5"), ["'cfl' is given twice"]),
    case("reset_up_twice", "tlsph/reset", dict(extra="fix r all tlsph/reset up 0.3 up 0.5"),
         ["'up' is given twice"]),
    case("sc_stiffness_twice", "tlsph/selfcontact", dict(extra=SC + "stiffness 80 stiffness 40"),
         ["'stiffness' is given twice"]),
    case("die_stiffness_twice", "tlsph/die", dict(extra=DIE + "stiffness 40"),
         ["'stiffness' is given twice"], stl="good"),
    case("die_offset_and_translate", "tlsph/die", dict(extra=DIE + "translate 0 0 1 offset 0 0 2"),
         ["'translate' is given twice"], stl="good"),
    case("pc_rho0_no_value", PAIR, dict(coeff="1 1 E 210 nu 0.3 rho0"), ["missing value for rho0"]),
    case("pc_no_nu", PAIR, dict(coeff="1 1 rho0 7.7e-6 E 210"), ["rho0, E and nu"]),
    case("pc_nu_minus_one", PAIR, dict(coeff="1 1 rho0 7.7e-6 E 210 nu -1"), ["nu must be in"]),
    case("pc_nu_above_half", PAIR, dict(coeff="1 1 rho0 7.7e-6 E 210 nu 0.7"), ["nu must be in"]),
    case("pc_E_negative", PAIR, dict(coeff="1 1 rho0 7.7e-6 E -210 nu 0.3"), ["E must be > 0"]),
    case("pc_skr_below_one", PAIR, dict(coeff=f"1 1 {STEEL} skr 0.5"), ["skr must be > 1"]),
    case("pc_eos_no_value", PAIR, dict(coeff=f"1 1 {STEEL} eos"), ["missing value for eos"]),
    case("pc_j2_H_negative", PAIR, dict(coeff=f"1 1 {STEEL} strength j2 0.5 -0.1"), ["H must be >= 0"]),
    case("pc_j2_sigma_zero", PAIR, dict(coeff=f"1 1 {STEEL} strength j2 0 0.1"), ["sigma_y must be > 0"]),
    case("pc_jc_too_few", PAIR, dict(coeff=f"1 1 {STEEL} strength johnson_cook 0.5 0.3"),
         ["missing value"]),
    case("pc_jc_A_zero", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("cook 0.5", "cook 0")),
         ["A must be > 0"]),
    case("pc_jc_epsdot0_zero", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("0.01 1.0", "0.01 0")),
         ["epsdot0 must be > 0"]),
    case("pc_jc_Tmelt_below_T0", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("1800", "200")),
         ["Tmelt must be > T0"]),
    case("pc_jc_B_negative", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("0.5 0.3 0.3", "0.5 -0.3 0.3")),
         ["johnson_cook B must be >= 0, got -0.3"]),
    case("pc_jc_n_negative", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("0.5 0.3 0.3", "0.5 0.3 -0.3")),
         ["johnson_cook n must be > 0, got -0.3"]),
    case("pc_jc_C_negative", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("0.01 1.0", "-0.01 1.0")),
         ["johnson_cook C must be >= 0, got -0.01"]),
    case("pc_jc_m_zero", PAIR, dict(coeff=f"1 1 {STEEL} " + JC.replace("1800 1.0", "1800 0")),
         ["johnson_cook m must be > 0, got 0"]),
    case("pc_failure_twice", PAIR,
         dict(coeff=f"1 1 {STEEL} failure stretch 0.5 failure stretch 0.8"),
         ["'failure stretch' is given twice"]),
    case("pc_keyword_twice", PAIR, dict(coeff=f"1 1 {STEEL} viscosity 0.6 0 viscosity 1.0 0"),
         ["'viscosity' is given twice"]),
    case("pc_eos_unknown", PAIR, dict(coeff=f"1 1 {STEEL} eos stiffened"),
         ["eos 'stiffened' unknown; expected log, linear, polynomial, none or shock"]),
    case("pc_eos_poly_too_few", PAIR, dict(coeff=f"1 1 {STEEL} eos polynomial 0 140 0"),
         ["missing value for eos polynomial c3"]),
    case("pc_eos_poly_c1_zero", PAIR, dict(coeff=f"1 1 {STEEL} eos polynomial 0 0 0 0"),
         ["eos polynomial c1 (the bulk modulus at J = 1) must be > 0, got 0"]),
    case("pc_eos_poly_text", PAIR, dict(coeff=f"1 1 {STEEL} eos polynomial 0 140 abc 0"),
         ["eos polynomial c2: expected a number, got 'abc'"], number=True),
    case("pc_eos_shock_c0", PAIR, dict(coeff=f"1 1 {STEEL} eos shock 0 1.49 2.17"),
         ["eos shock c0 must be > 0, got 0"]),
    case("pc_eos_shock_s", PAIR, dict(coeff=f"1 1 {STEEL} eos shock 4570 -1 2.17"),
         ["eos shock s must be >= 0, got -1"]),
    case("pc_eos_shock_gamma", PAIR, dict(coeff=f"1 1 {STEEL} eos shock 4570 1.49"),
         ["missing value for eos shock Gamma"]),
    case("pc_heating_elastic", PAIR, dict(coeff=f"1 1 {STEEL} heating 0.9 460"),
         ["heating needs a plastic strength model"]),
    case("pc_heating_cp_zero", PAIR, dict(coeff=f"1 1 {STEEL} strength j2 0.5 0 heating 0.9 0"),
         ["cp must be > 0"]),
    case("pc_failure_no_value", PAIR, dict(coeff=f"1 1 {STEEL} failure stretch"),
         ["failure needs a kind and a value"]),
    case("pc_failure_negative", PAIR, dict(coeff=f"1 1 {STEEL} failure plastic_strain -0.2"),
         ["failure plastic_strain must be > 0"]),
    case("pc_failure_unknown", PAIR, dict(coeff=f"1 1 {STEEL} failure cracks 0.2"),
         ["failure 'cracks' unknown; expected plastic_strain, principal_stress, principal_strain, "
          "johnson_cook or stretch"]),
    case("pc_failure_stress_zero", PAIR, dict(coeff=f"1 1 {STEEL} failure principal_stress 0"),
         ["failure principal_stress must be > 0, got 0"]),
    case("pc_failure_jc_too_few", PAIR, dict(coeff=f"1 1 {STEEL} failure johnson_cook 0.05 0.1 -1.5"),
         ["missing value for failure johnson_cook D4"]),
    case("pc_failure_jc_strain", PAIR,
         dict(coeff=f"1 1 {STEEL} failure johnson_cook -0.2 0.1 -1.5 0 1"),
         ["D1 + D2 (the failure strain at zero triaxiality) must be > 0, got -0.1"]),
    case("pc_failure_jc_epsdot0", PAIR,
         dict(coeff=f"1 1 {STEEL} failure johnson_cook 0.05 0.1 -1.5 0 0"),
         ["failure johnson_cook epsdot0 must be > 0, got 0"]),
    case("pc_failure_jc_twice", PAIR,
         dict(coeff=f"1 1 {STEEL} failure johnson_cook 0.05 0.1 -1.5 0 1 failure johnson_cook 0.1 0.1 0 0 1"),
         ["'failure johnson_cook' is given twice"]),
    case("pc_viscosity_one_value", PAIR, dict(coeff=f"1 1 {STEEL} viscosity 0.6"), ["missing value"]),
    case("pc_strength_no_value", PAIR, dict(coeff=f"1 1 {STEEL} strength"),
         ["missing value for strength"]),
    case("pc_consistency_negative", PAIR, dict(coeff=f"1 1 {STEEL} consistency -0.3"),
         ["consistency kc must be >= 0"]),
    case("pc_consistency_no_value", PAIR, dict(coeff=f"1 1 {STEEL} consistency"),
         ["missing value"]),
    # ---- fix tlsph/state
    case("state_volume_zero", "tlsph/state", dict(state="fix state all tlsph/state volume 0"),
         ["volume must be > 0"]),
    case("state_volume_no_value", "tlsph/state", dict(state="fix state all tlsph/state volume"),
         ["missing argument"]),
    case("state_volume_text", "tlsph/state",
         dict(state="fix state all tlsph/state volume big"), ["volume: expected a number, got 'big'"],
         number=True),
    # ---- fix tlsph/integrate
    case("integ_cfl_zero", "tlsph/integrate", dict(integ="cfl 0"), ["cfl must be in (0, 1]"]),
    case("integ_cfl_no_value", "tlsph/integrate", dict(integ="cfl"), ["missing argument"]),
    case("integ_cfl_text", "tlsph/integrate", dict(integ="cfl fast"),
         ["cfl: expected a number, got 'fast'"], number=True),
    case("integ_dtmax_negative", "tlsph/integrate", dict(integ="cfl 0.3 dtmax -1"),
         ["dtmax must be > 0"]),
    case("integ_dtmax_without_cfl", "tlsph/integrate", dict(integ="dtmax 0.001"),
         ["dtmax caps the cfl step: give cfl too"]),
    case("integ_cfl_without_pair", "tlsph/integrate", dict(integ="cfl 0.3", **ZERO),
         ["cfl requires pair_style tlsph"]),
    # ---- fix tlsph/reset
    case("reset_every_zero", "tlsph/reset", dict(extra="fix r all tlsph/reset every 0"),
         ["every must be > 0"]),
    case("reset_up_no_value", "tlsph/reset", dict(extra="fix r all tlsph/reset up"),
         ["missing argument"]),
    case("reset_every_text", "tlsph/reset", dict(extra="fix r all tlsph/reset every often"),
         ["every: expected an integer, got 'often'"], number=True),
    case("reset_every_fraction", "tlsph/reset", dict(extra="fix r all tlsph/reset every 2.5"),
         ["every: expected an integer, got '2.5'"], number=True),
    case("reset_up_text", "tlsph/reset", dict(extra="fix r all tlsph/reset up far"),
         ["up: expected a number, got 'far'"], number=True),
    case("reset_two", "tlsph/reset",
         dict(extra="fix r1 all tlsph/reset up 0.3\nfix r2 all tlsph/reset up 0.5"),
         ["Only one fix tlsph/reset"]),
    case("reset_without_pair", "tlsph/reset", dict(extra="fix r all tlsph/reset up 0.3", **ZERO),
         ["requires pair_style tlsph"]),
    # ---- fix tlsph/symmetry
    case("sym_no_plane", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry"),
         ["needs at least one plane"]),
    case("sym_unknown_kw", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry w 0"),
         ["keyword 'w'", "expected x, y or z"]),
    case("sym_no_value", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry x"),
         ["expected the plane's coordinate"]),
    case("sym_text", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry x left"),
         ["x: expected a number, got 'left'"], number=True),
    case("sym_twice", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry x -1 x -2"),
         ["'x' is given twice"]),
    case("sym_on_plane", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry x 0"),
         ["atoms lie on the plane"]),
    case("sym_both_sides", "tlsph/symmetry", dict(extra="fix s all tlsph/symmetry y 2.5"),
         ["atoms lie on both sides", "model one side only"]),
    case("sym_periodic", "tlsph/symmetry",
         dict(boundary="p s s", extra="fix s all tlsph/symmetry x -0.5"),
         ["periodic along x"]),
    # ---- fix tlsph/die: arguments
    case("die_no_stiffness", "tlsph/die", dict(extra="fix die all tlsph/die plane.stl"),
         ["needs the contact stiffness"], stl="good"),
    case("die_stiffness_negative", "tlsph/die",
         dict(extra="fix die all tlsph/die plane.stl stiffness -80"),
         ["stiffness must be > 0"], stl="good"),
    case("die_stiffness_no_value", "tlsph/die",
         dict(extra="fix die all tlsph/die plane.stl stiffness"), ["missing argument"], stl="good"),
    case("die_stiffness_text", "tlsph/die", dict(extra=DIE.replace("80", "hard")),
         ["stiffness: expected a number, got 'hard'"], stl="good", number=True),
    case("die_translate_text", "tlsph/die", dict(extra=DIE + "translate 0 zero 0"),
         ["translate: expected a number, got 'zero'"], stl="good", number=True),
    case("die_velocity_text", "tlsph/die", dict(extra=DIE + "velocity 0 0 down"),
         ["velocity: expected a number, got 'down'"], stl="good", number=True),
    case("die_vtp_text", "tlsph/die", dict(extra=DIE + "vtp ten map"),
         ["vtp: expected an integer, got 'ten'"], stl="good", number=True),
    case("die_unknown_kw", "tlsph/die", dict(extra=DIE + "colour red"), ["'colour'"], stl="good"),
    case("die_rotate_too_few", "tlsph/die", dict(extra=DIE + "rotate 0 0 1"),
         ["missing argument"], stl="good"),
    case("die_rotate_zero_axis", "tlsph/die", dict(extra=DIE + "rotate 0 0 0 30"),
         ["axis must be nonzero"], stl="good"),
    case("die_aspect_below_one", "tlsph/die", dict(extra=DIE + "aspect 0.5"),
         ["aspect must be >= 1 or none, got 0.5"], stl="good"),
    case("die_aspect_differs", "tlsph/die",
         dict(extra=DIE + "surface yes aspect 3\n" + DIE.replace("fix die", "fix die2") + "surface yes"),
         ["aspect 3 differs from fix die2's 2"], stl="good"),
    case("die_scale_zero", "tlsph/die", dict(extra=DIE + "scale 0"), ["scale must be > 0"], stl="good"),
    case("die_friction_negative", "tlsph/die", dict(extra=DIE + "friction -0.1"),
         ["friction must be >= 0"], stl="good"),
    case("die_friction_factor_above_one", "tlsph/die",
         dict(extra=DIE + "friction_factor 1.5 shear_yield 0.3"), ["friction_factor must be <= 1"],
         stl="good"),
    case("die_friction_factor_no_k", "tlsph/die", dict(extra=DIE + "friction_factor 0.5"),
         ["needs the shear yield stress"], stl="good"),
    case("die_velocity_and_move", "tlsph/die", dict(extra=DIE + "velocity 0 0 -1 move 0 0 1"),
         ["only one of velocity and move"], stl="good"),
    case("die_stroke_negative", "tlsph/die", dict(extra=DIE + "velocity 0 0 -1 stroke -2"),
         ["stroke must be > 0"], stl="good"),
    case("die_surface_word", "tlsph/die", dict(extra=DIE + "surface maybe"),
         ["surface must be yes or no"], stl="good"),
    case("die_oriented_word", "tlsph/die", dict(extra=DIE + "oriented 1"),
         ["oriented must be yes or no"], stl="good"),
    case("die_oriented_flipped", "tlsph/die", dict(extra=DIE + "oriented yes"),
         ["oriented yes needs facets wound one way", "1 shared edges"], stl="flipped"),
    case("die_surface_no_pair", "tlsph/die", dict(ZERO, extra=DIE + "surface yes"),
         ["surface yes requires pair_style tlsph"], stl="good"),
    case("die_vtp_zero", "tlsph/die", dict(extra=DIE + "vtp 0 map"), ["vtp interval must be > 0"],
         stl="good"),
    case("die_variable_missing", "tlsph/die", dict(extra=DIE + "velocity 0 0 v_nope"),
         ["variable 'nope' does not exist"], stl="good"),
    case("die_variable_atom_style", "tlsph/die",
         dict(extra="variable vz atom -z\n" + DIE + "velocity 0 0 v_vz"), ["not equal-style"],
         stl="good"),
    case("die_2d", "tlsph/die", dict(dim=2, boundary="s s p", lattice="sq", zrange="-0.5 0.5", extra=DIE),
         ["requires a 3d simulation"], stl="good"),
    case("die_no_state", "tlsph/die", dict(state="", extra=DIE, **ZERO),
         ["fix tlsph/state"], stl="good"),
    # ---- fix tlsph/die: STL files
    case("stl_missing_file", "tlsph/die", dict(extra=DIE.replace("plane.stl", "nowhere.stl")),
         ["cannot open STL file", "nowhere.stl"]),
    case("stl_directory", "tlsph/die", dict(pre="shell mkdir -p adir", extra=DIE.replace("plane.stl", "adir")),
         ["STL file", "adir"]),
    case("stl_fifo", "tlsph/die", dict(pre="shell mkfifo afifo", extra=DIE.replace("plane.stl", "afifo")),
         ["STL file 'afifo' is not a regular file"]),
    case("stl_device", "tlsph/die", dict(extra=DIE.replace("plane.stl", "/dev/zero")),
         ["STL file '/dev/zero' is not a regular file"]),
    case("die_vtp_disk_full", "tlsph/die",
         dict(extra="shell ln -sf /dev/full map.5.vtp\n" + DIE + "vtp 5 map", nrun=5),
         ["cannot write VTP file 'map.5.vtp'", "No space left"], stl="good"),
    case("die_scale_overflow", "tlsph/die", dict(extra=DIE + "scale 1e308"),
         ["overflow", "scale 1e+308"], stl="good"),
    case("stl_empty", "tlsph/die", dict(extra=DIE), ["STL file", "plane.stl", "truncated: 0 bytes"], stl="empty"),
    case("stl_two_vertices", "tlsph/die", dict(extra=DIE), ["line", "2 vertices, expected 3"],
         stl="two_vertices"),
    case("stl_four_vertices", "tlsph/die", dict(extra=DIE), ["line", "4 vertices, expected 3"],
         stl="four_vertices"),
    case("stl_nan", "tlsph/die", dict(extra=DIE), ["line 12", "facet 2 vertex 2", "non-finite"], stl="nan"),
    case("stl_inf", "tlsph/die", dict(extra=DIE), ["line 5", "non-finite"], stl="inf"),
    case("stl_word_for_number", "tlsph/die", dict(extra=DIE), ["line", "expected a number", "'x'"],
         stl="word"),
    case("stl_no_endsolid", "tlsph/die", dict(extra=DIE), ["unexpected end of file"],
         stl="no_endsolid"),
    case("stl_no_outer_loop", "tlsph/die", dict(extra=DIE), ["expected 'outer'"], stl="no_outer_loop"),
    case("stl_only_degenerate", "tlsph/die", dict(extra=DIE), ["plane.stl", "all 2 facets are degenerate"], stl="degenerate"),
    case("stl_empty_solid", "tlsph/die", dict(extra=DIE), ["plane.stl", "no facets"], stl="empty_solid"),
    case("stl_binary_truncated", "tlsph/die", dict(extra=DIE), ["binary", "truncated"],
         stl="bin_truncated"),
    case("stl_binary_count_high", "tlsph/die", dict(extra=DIE), ["binary", "announces 1000 facets"],
         stl="bin_count_high"),
    case("stl_binary_nan", "tlsph/die", dict(extra=DIE), ["binary", "facet 1", "non-finite"], stl="bin_nan"),
    case("stl_binary_no_facets", "tlsph/die", dict(extra=DIE), ["binary", "no facets"],
         stl="bin_zero_facets"),
    case("stl_garbage", "tlsph/die", dict(extra=DIE), ["binary", "plane.stl", "truncated"], stl="garbage"),
    # ---- fix tlsph/selfcontact
    case("sc_no_stiffness", "tlsph/selfcontact", dict(extra=SC + "hertz 1.0"),
         ["needs the contact stiffness"]),
    case("sc_unknown_kw", "tlsph/selfcontact", dict(extra=SC + "stiffness 80 friction 0.2"),
         ["'friction'"]),
    case("sc_hertz_zero", "tlsph/selfcontact", dict(extra=SC + "stiffness 80 hertz 0"),
         ["hertz must be > 0"]),
    case("sc_damping_negative", "tlsph/selfcontact", dict(extra=SC + "stiffness 80 damping -1"),
         ["damping must be >= 0"]),
    case("sc_stiffness_text", "tlsph/selfcontact", dict(extra=SC + "stiffness soft"),
         ["stiffness: expected a number, got 'soft'"], number=True),
    case("sc_odd_args", "tlsph/selfcontact", dict(extra=SC + "stiffness"), ["missing argument"]),
    case("sc_radius_too_large", "tlsph/selfcontact", dict(extra=SC + "stiffness 80 radius 5"),
         ["contact distance", "exceeds"]),
    case("sc_without_pair", "tlsph/selfcontact", dict(extra=SC + "stiffness 80", state="", **ZERO),
         ["fix tlsph/state"]),
    # ---- computes
    case("energy_argument", "tlsph/energy", dict(extra="compute e all tlsph/energy total"),
         ["takes no arguments"]),
    case("energy_without_pair", "tlsph/energy",
         dict(extra="compute e all tlsph/energy\nthermo_style custom step c_e[1]", **ZERO),
         ["requires pair_style tlsph"]),
    case("stress_keyword", "tlsph/stress", dict(extra="compute s all tlsph/stress total"),
         ["'total' unknown"]),
    case("defgrad_keyword", "tlsph/defgrad", dict(extra="compute F all tlsph/defgrad log"),
         ["'log' unknown"]),
    case("ellipsoid_keyword", "tlsph/ellipsoid", dict(extra="compute el all tlsph/ellipsoid green"),
         ["'green' unknown"]),
    case("hgerror_keyword", "tlsph/hgerror", dict(extra="compute hg all tlsph/hgerror total"),
         ["'total' unknown"]),
    case("damage_keyword", "tlsph/damage", dict(extra="compute d all tlsph/damage fraction"),
         ["'fraction' unknown"]),
    case("history_no_name", "tlsph/history", dict(extra="compute h all tlsph/history"),
         ["needs at least one name"]),
    case("history_unknown_name", "tlsph/history",
         dict(extra="compute h all tlsph/history plastic_strain damge"),
         ["'damge' unknown", "plastic_strain", "temperature", "damage"]),
    case("history_name_twice", "tlsph/history",
         dict(extra="compute h all tlsph/history temperature temperature"),
         ["'temperature' is given twice"]),
    case("strain_keyword_twice", "tlsph/strain", dict(extra="compute e all tlsph/strain log log"),
         ["'log' is given twice"]),
    case("stress_without_pair", "tlsph/stress",
         dict(extra="compute s all tlsph/stress\ndump d all custom 1 d.dump id c_s[1]", **ZERO),
         ["requires pair_style tlsph"]),
    # ---- restart files from another layout or LAMMPS version (scripted below)
    case("restart_state_layout", "tlsph/state", None, ["layout version 99", "reads version"],
         script="state_layout"),
    case("restart_die_record", "tlsph/die", None, ["restart record version 7"], script="die_record"),
    case("restart_selfcontact_record", "tlsph/selfcontact", None,
         ["restart record version 1", "reads 2"], script="selfcontact_record"),
    case("restart_integrate_record", "tlsph/integrate", None, ["record version 99", "reads version 1"],
         script="integrate_record"),
    case("restart_die_other_mesh", "tlsph/die", None, ["restart file has a die with 8 faces", "has 2"],
         script="die_mesh"),
    case("restart_state_other_id", "pair tlsph", None,
         ["holds the particles' reference configuration and history in fix tlsph/state 'state'",
          "defines it as 'hist'"], script="state_id"),
    case("restart_other_lammps", "restart file", None, ["Invalid flag in header section of restart file"],
         script="other_lammps"),
]

RESULTS = {}
# make stability runs the catalogue on 2 ranks as well (TLSPH_BAD_INPUT_RANKS=2)
RANKS = int(os.environ.get("TLSPH_BAD_INPUT_RANKS", "1"))

RESTART_WRITE = BASE.format(**{**GOOD, "coeff": f"1 1 {STEEL} strength j2 0.5 0.002",
                               "extra": DIE + "friction 0.2\n" + SC + "stiffness 80\n"
                                        "velocity all set 0 0 -1\ntimestep 1e-5",
                               "nrun": "5\nwrite_restart w.restart"})
RESTART_READ = """
read_restart w.restart
comm_modify vel yes
fix state all tlsph/state
fix die all tlsph/die {stl} stiffness 80 friction 0.2
fix sc all tlsph/selfcontact stiffness 80
fix int all tlsph/integrate
run 5
"""


def patch(path, old, new):
    data = path.read_bytes()
    assert data.count(old) == 1, "restart record not found exactly once"
    path.write_bytes(data.replace(old, new))


def scripted(c, tmp_path):
    """Runs a restart case: write a restart file, alter it (or switch host), read it."""
    (tmp_path / "plane.stl").write_text(STL["good"])
    host = None
    if c["script"] == "other_lammps":
        # LAMMPS reads restart files of older versions, not of newer ones: a file written
        # by the newer of the two hosts is offered to the older one
        host = "debian" if HOST_VERSIONS["pypi"] > HOST_VERSIONS["debian"] else "pypi"
        other = "pypi" if host == "debian" else "debian"
        if not (ROOT / "build" / host / "tlsphplugin.so").exists() or \
                not (ROOT / "build" / other / "tlsphplugin.so").exists():
            pytest.skip("needs both hosts built")
        lmp(RESTART_WRITE, tmp_path, host=other, np_ranks=RANKS)
    else:
        lmp(RESTART_WRITE, tmp_path, np_ranks=RANKS)
    rst = tmp_path / "w.restart"
    stl = "plane.stl"
    if c["script"] == "state_layout":
        # fix tlsph/state global record: int size 64, then 7, version 11, capacity, built, 4 works
        patch(rst, struct.pack("<i", 64) + struct.pack("<dd", 7.0, 11.0),
              struct.pack("<i", 64) + struct.pack("<dd", 7.0, 99.0))
    elif c["script"] == "die_record":
        # fix tlsph/die global record: int size (17 + 2 x 8 faces) x 8, then version 3, 8 faces
        patch(rst, struct.pack("<i", 264) + struct.pack("<dd", 3.0, 8.0),
              struct.pack("<i", 264) + struct.pack("<dd", 7.0, 8.0))
    elif c["script"] == "selfcontact_record":
        # fix tlsph/selfcontact global record: int size 24, then -version 2, 0 events: the
        # record of an older plugin (size 8, the event count first)
        patch(rst, struct.pack("<i", 24) + struct.pack("<dd", -2.0, 0.0),
              struct.pack("<i", 24) + struct.pack("<dd", 0.0, 0.0))
    elif c["script"] == "integrate_record":
        # fix tlsph/integrate global record: int size 24, then version 1, no forces, no limit
        patch(rst, struct.pack("<i", 24) + struct.pack("<ddd", 1.0, 0.0, 0.0),
              struct.pack("<i", 24) + struct.pack("<ddd", 99.0, 0.0, 0.0))
    elif c["script"] == "die_mesh":
        stlgen.write_ascii(tmp_path / "coarse.stl", stlgen.plane(half=10.0, n=1, z=-0.5))
        stl = "coarse.stl"
    read = RESTART_READ.format(stl=stl)
    if c["script"] == "state_id":    # the state fix defined again under another ID
        read = read.replace("fix state all tlsph/state", "fix hist all tlsph/state")
    return lmp(read, tmp_path, check=False, host=host, np_ranks=RANKS)


HOST_VERSIONS = {"pypi": 20250722, "debian": 20250204}


@pytest.mark.parametrize("c", CASES, ids=[c["name"] for c in CASES])
def test_bad_input_stops_cleanly(tmp_path, c):
    RESULTS[c["name"]] = False
    if c["script"]:
        run = scripted(c, tmp_path)
    else:
        if c["stl"]:
            data = STL[c["stl"]]
            path = tmp_path / "plane.stl"
            path.write_bytes(data) if isinstance(data, bytes) else path.write_text(data)
        run = lmp(BASE.format(**{**GOOD, **c["changes"]}), tmp_path, check=False, np_ranks=RANKS)
    assert 0 < run.rc < 128, f"exit {run.rc}\n{run.out[-2000:]}"
    errors = run.errors()
    assert errors, run.out[-2000:]
    err = " ".join(errors)
    assert re.search(c["style"], err, re.IGNORECASE), f"{c['style']!r} not in {err!r}"
    if os.environ.get("TLSPH_SHOW_ERRORS"):
        print(f"\n{c['name']}: rc {run.rc}: {err}")
    for w in c["words"]:
        assert w.lower() in err.lower(), f"{w!r} not in {err!r}"
    RESULTS[c["name"]] = True


def test_base_inputs_are_valid(tmp_path):
    # the base input (with the good die) runs, so each case fails for its own reason
    (tmp_path / "plane.stl").write_text(STL["good"])
    run = lmp(BASE.format(**{**GOOD, "extra": DIE + "friction 0.2\n" + SC + "stiffness 80"}),
              tmp_path)
    assert not run.errors()


def test_catalogue_size_and_summary():
    import test_errors
    assert len(CASES) >= 40
    names = [c["name"] for c in CASES]
    assert len(set(names)) == len(names)
    styles = {c["style"] for c in CASES}
    passed = sum(RESULTS.values())
    out = Path(os.environ.get("TLSPH_STABILITY_DIR", BUILD.parent / "stability"))
    out.mkdir(parents=True, exist_ok=True)
    summary = dict(host=os.environ.get("TLSPH_HOST", "pypi"), size=len(CASES), run=len(RESULTS),
                   passed=passed, failed=sorted(k for k, v in RESULTS.items() if not v),
                   number_cases=sum(c["number"] for c in CASES),
                   also_in_test_errors=len(test_errors.CASES),
                   styles=len(styles), ranks=RANKS)
    tag = summary["host"] + ("" if RANKS == 1 else f".np{RANKS}")
    (out / f"bad_input.{tag}.json").write_text(json.dumps(summary, indent=1))
    if RANKS == 1:
        (out / "bad_input.json").write_text(json.dumps(summary, indent=1))
    if len(RESULTS) == len(CASES):    # the whole catalogue ran in this session
        assert passed == len(CASES), summary["failed"]
