"""LAMMPS's own MACHDYN examples aluminum_strip_pull and rubber_strip_pull, side by side.

The original input (examples/PACKAGES/machdyn/NAME/in.NAME of the Debian LAMMPS source
tree) and its translation by tools/machdyn2tlsph run in the same LAMMPS binary, shortened
(aluminum 1300 of its 2000 steps: the elastic part, the yield point at about 0.45 % strain
and the start of plastic flow, 0.6 % strain; rubber 800 of its 2500 steps: 3.3 % strain);
about a second for each pair of runs. Their stress-strain curves (the examples' own
fix print stress_strain.dat) are compared at equal strain: the RMS and largest stress
difference over the common strain range relative to the largest stress, and the initial
slope. Uses examples/machdyn-examples/compare.py; doc/machdyn-comparison.md ("LAMMPS's
MACHDYN examples side by side") has the full-length numbers.

Two configurations, two tolerances:

* `original` (q1 0.56 / 0.06, hg 10, MACHDYN's smd/adjust_dt, the plugin's fixed step):
  measured RMS 3.6e-3 / 6.6e-4, largest 1.5e-2 / 2.0e-3 (aluminum / rubber), slope
  1.2e-3 / 5.6e-4. The codes define artificial viscosity and hourglass control differently
  (MACHDYN's viscosity also acts on separating pairs; its hourglass force turns viscous at
  a different plastic-strain switch), and MACHDYN's adaptive step shifts the yield-point
  ringing; in the full-length aluminum run these give 1.0-1.2 % in plastic flow. Asserted:
  RMS < 1e-2, largest < 3e-2, slope < 5e-3 (2-4 x the largest measured at this length and
  below the full-length differences' size, so a real change of the plugin's core shows).
* `q0hg0_fixeddt` (q1 = q2 = hg = 0 and MACHDYN on the translation's fixed step): the two
  codes then solve the same discrete equations except for MACHDYN's end-of-step velocity
  estimate in the rate of deformation and its (J2 - sigma_y)/3G return to the old flow
  stress (the plugin: 3G + H to the new one). Measured RMS 2.5e-4 / 5.6e-4, largest
  5.9e-4 / 1.4e-3, slope 2.2e-4 / 2.9e-4. Asserted: RMS < 2e-3, largest < 5e-3,
  slope < 1e-3.
"""
import sys

import pytest

from conftest import BUILD, HOST, ROOT

sys.path.insert(0, str(ROOT / "examples" / "machdyn-examples"))
import compare  # noqa: E402

STEPS = {"aluminum_strip_pull": 1300, "rubber_strip_pull": 800}
TOL = {"original": {"rms": 1e-2, "max": 3e-2, "slope": 5e-3},
       "q0hg0_fixeddt": {"rms": 2e-3, "max": 5e-3, "slope": 1e-3}}


@pytest.mark.parametrize("config", list(TOL))
@pytest.mark.parametrize("name", list(STEPS))
def test_machdyn_example_side_by_side(tmp_path, name, config):
    ex = compare.example_input(name)
    if not ex.is_file():
        pytest.skip(f"LAMMPS source example not found: {ex} (Debian source tree, "
                    "DEBIAN_SRC of ~/.cache/tlsph/hosts-source.env; make hosts)")
    res, curves = compare.run_example(name, config, tmp_path, host=HOST, build=BUILD,
                                      steps=STEPS[name])
    for code in compare.CODES:
        assert res["runs"][code]["steps"] == STEPS[name], res["runs"]
    # the aluminum translation needs --drop-output (compute smd/tlsph/dt), the rubber one not
    assert res["tool_args"] == (["--drop-output"] if name.startswith("aluminum") else [])
    summary = (f"{name} {config}: RMS {res['rms_diff_rel_max_stress']:.2e}, largest "
               f"{res['max_diff_rel_max_stress']:.2e}, slope {res['slope_rel_diff']:+.2e} "
               f"({res['slope_GPa']}), final strain {res['final_strain']}")
    print(summary)

    # the scene is what it should be, in both codes
    for code in compare.CODES:
        e, s = curves[code]
        if name.startswith("aluminum"):
            # yielded (Johnson-Cook A = 0.324 GPa; the 2d strip's flow stress about 0.4 GPa)
            assert e[-1] > 0.0055 and 0.38 < s.max() < 0.43, (code, e[-1], s.max())
        else:
            # linear elastic, initial slope about the example's 1.1 GPa (plot.gpl)
            assert e[-1] > 0.03 and 1.1 < res["slope_GPa"][code] < 1.25, res["slope_GPa"]

    tol = TOL[config]
    assert res["rms_diff_rel_max_stress"] < tol["rms"], summary
    assert res["max_diff_rel_max_stress"] < tol["max"], summary
    assert abs(res["slope_rel_diff"]) < tol["slope"], summary
