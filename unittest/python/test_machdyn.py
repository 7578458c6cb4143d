"""Oracle 7: the plugin and MACHDYN (pair smd/tlsph) side by side, in the same LAMMPS binary,
on one scene: a 10 x 10 x 20 mm steel block (paper Table 2 steel) whose two end layers at
each end are driven toward each other at 5 mm/ms (examples/machdyn-compare/in.block.*).
Shortened to 2000 steps (1 mm of end travel, 5% nominal strain, well into plastic flow).
Reaction-force history (peak and final force), max plastic strain and the final lateral
extent at mid-height must agree within 5%.

Fair settings: q1 = 0 and Hg = 0 in both. The two codes define viscosity and hourglass
control differently (MACHDYN's hourglass force turns viscous once eps_p > 1e-3 while the
plugin keeps the stiffness form; MACHDYN's viscosity also acts on separating pairs and is
regularised differently), so with Hg = 10 the flow force differs by 14% at 5% strain and
38% at 15% for reasons of definition, not of the TLSPH core; with q1 = 0.6 by 1%.
doc/machdyn-comparison.md has the numbers.
"""
import sys

from conftest import ROOT, lmp

sys.path.insert(0, str(ROOT / "examples" / "machdyn-compare"))
import compare  # noqa: E402

STEPS = 2000
TOL = 0.05


def test_block_compression_matches_machdyn(tmp_path):
    args = ["-var", "steps", str(STEPS), "-var", "nout", "5"]
    for code in compare.CODES:
        src = (ROOT / "examples" / "machdyn-compare" / f"in.block.{code}").read_text()
        run = lmp(src, tmp_path, extra_args=args)
        assert not run.errors(), run.errors()
        assert f"for {STEPS} steps with 2000 atoms" in run.out
    res, hist = compare.analyse(tmp_path)

    # the scene is what it should be: 1 mm end travel, flow force above sigma_y A0 = 50 kN,
    # substantial plastic strain and barrelling, in both codes
    for c in compare.CODES:
        assert abs(res["final_displacement_mm"][c] - 1.0) < 1e-6, res
        assert res["final_force_kN"][c] > 50.0, res
        assert res["max_plastic_strain"][c] > 0.1, res
        assert res["bulge_mm"][c] > 0.3, res

    d = res["rel_diff"]
    assert d["peak_force"] < TOL, res
    assert d["final_force"] < TOL, res
    assert res["force_rms_diff_rel_peak"] < TOL, res
    assert d["max_plastic_strain"] < TOL, res
    assert d["lateral_extent"] < TOL, res
    assert d["bulge"] < TOL, res
