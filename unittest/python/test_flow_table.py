"""Tabulated flow stress (pair_coeff ... strength table file.csv) under the exactly imposed
isochoric uniaxial stretch of test_johnson_cook.py, against the models a table can
reproduce:
- a table of sigma_y + H eps_p on two strains gives the j2 run to round-off (the linear
  interpolation is exact for it);
- a table sampled from Johnson-Cook on a grid (101 strains, 3 strain rates, 4
  temperatures; its rate term is linear in ln(rate) and its thermal term, m = 1, linear
  in T, so only eps^n is interpolated) follows the Johnson-Cook run with plastic heating:
  flow stress and temperature within 0.2 %;
- the table travels in the restart file: a run continued from a restart written half-way
  ends where the uninterrupted run ends;
- a table with a temperature axis needs the initial temperature, and a missing or bad file
  stops with an error naming the pair style and the file.
"""
import numpy as np
import pytest

from conftest import STEEL, header, lmp, read_dump
from test_johnson_cook import A, B, BETA, C, CP, DT, EPS0, M, N, RATE, STEPS, STRETCH, T0, TM, jc


def stretch(coeff):
    return header(box="0 5 0 5 0 5", coeff=STEEL + " skr 2.01 " + coeff) + STRETCH + f"""
compute s all tlsph/stress
timestep {DT}
run {STEPS}
dump d all custom 1 out.dump id c_s[7] f_state[12] f_state[13] f_state[25]
dump_modify d format float %.15g
run 0
"""


def write_table(path, strains, rates, temps, f):
    rows = ["strain, strain_rate, temperature, flow_stress"]
    rows += [f"{float(e)!r}, {float(r)!r}, {float(T)!r}, {float(f(e, r, T))!r}"
             for T in temps for r in rates for e in strains]
    path.write_text("\n".join(rows) + "\n")


def test_table_reproduces_j2(tmp_path):
    sy, H = 0.5, 0.2
    (tmp_path / "tab").mkdir()
    (tmp_path / "tab" / "j2.csv").write_text(f"strain,flow_stress\n0,{sy!r}\n10,{sy + 10 * H!r}\n")
    lmp(stretch(f"strength j2 {sy} {H}"), tmp_path / "j2")
    lmp(stretch("strength table j2.csv"), tmp_path / "tab")
    a, b = read_dump(tmp_path / "j2" / "out.dump"), read_dump(tmp_path / "tab" / "out.dump")
    assert a["f_state[12]"].min() > 0.4    # plastic flow to about eps_p 0.5
    for col in ("c_s[7]", "f_state[12]"):
        np.testing.assert_allclose(b[col], a[col], rtol=1e-10, atol=0)


def test_table_follows_johnson_cook_with_heating(tmp_path):
    heat = f"heating {BETA} {CP}"
    (tmp_path / "tab").mkdir()
    write_table(tmp_path / "tab" / "jc.csv", np.linspace(0.0, 1.0, 101), [0.1, EPS0, 10.0],
                [T0, 600.0, 900.0, 1200.0], lambda e, r, T: jc(e, r, T))
    lmp(stretch(f"strength johnson_cook {A} {B} {N} {C} {EPS0} {T0} {TM} {M} {heat}"),
        tmp_path / "jc")
    r = lmp(stretch(f"strength table jc.csv temperature {T0} {heat}"), tmp_path / "tab")
    assert "101 strains" in r.out and "4 temperatures" in r.out    # the log describes it
    a, b = read_dump(tmp_path / "jc" / "out.dump"), read_dump(tmp_path / "tab" / "out.dump")
    assert a["f_state[25]"].min() > T0 + 50    # heated: the thermal axis is used
    for col in ("c_s[7]", "f_state[12]", "f_state[25]"):
        np.testing.assert_allclose(b[col], a[col], rtol=2e-3)


def test_table_travels_in_the_restart(tmp_path):
    for d in ("whole", "first"):
        (tmp_path / d).mkdir()
        write_table(tmp_path / d / "t.csv", [0.0, 0.3, 1.0], [0.1, 10.0], [0.0],
                    lambda e, r, T: 0.5 + 0.4 * e ** 0.5 + 0.02 * np.log(r))
    lmp(stretch("strength table t.csv"), tmp_path / "whole")
    script = stretch("strength table t.csv")
    lmp(script[:script.index(f"run {STEPS}")] + f"run {STEPS // 2}\nwrite_restart half.restart\n",
        tmp_path / "first")
    (tmp_path / "first" / "t.csv").unlink()    # the restart must not need the file
    lmp(f"""
read_restart ../first/half.restart
comm_modify vel yes
neighbor 0.3 bin
fix state all tlsph/state
{STRETCH}
compute s all tlsph/stress
timestep {DT}
run {STEPS - STEPS // 2}
dump d all custom 1 out.dump id c_s[7] f_state[12]
dump_modify d format float %.15g
run 0
""", tmp_path / "second")
    a, b = read_dump(tmp_path / "whole" / "out.dump"), read_dump(tmp_path / "second" / "out.dump")
    assert a["f_state[12]"].min() > 0.4
    for col in ("c_s[7]", "f_state[12]"):
        np.testing.assert_allclose(b[col], a[col], rtol=1e-9)


@pytest.mark.parametrize("content,coeff,words", [
    (None, "strength table missing.csv", ["cannot open flow stress table 'missing.csv'"]),
    ("strain,flow_stress\n0,0.5\n1,x\n", "strength table t.csv", ["'t.csv' line 3", "got 'x'"]),
    ("strain,temperature,flow_stress\n0,300,0.5\n0,900,0.3\n", "strength table t.csv",
     ["depends on temperature", "give the initial temperature"]),
    ("strain,flow_stress\n0,0.5\n", "strength table", ["missing file name"]),
])
def test_bad_table_stops_with_a_clear_error(tmp_path, content, coeff, words):
    if content is not None:
        (tmp_path / "t.csv").write_text(content)
    r = lmp(header(coeff=STEEL + " " + coeff) + "run 0\n", tmp_path, check=False)
    assert 0 < r.rc < 128, r.out[-2000:]
    err = " ".join(r.errors())
    assert "Pair tlsph" in err, r.out[-2000:]
    for w in words:
        assert w in err, err
