"""A run killed in the middle (SIGKILL, no clean-up) and continued from its newest
periodic restart file reaches the same final state as the uninterrupted run (issue 8).

The scene exercises all the state that must survive: a steel block pressed between two
STL dies with friction (die displacement, contact work, per-atom friction history), J2
plasticity (unrotated stress, plastic strain), displacement-triggered reference resets
(reference configuration, cumulative F, partners rebuilt, reset counters), self-contact
(event count) and the energy terms of compute tlsph/energy. `restart 500 rst.*` writes
the periodic files; the killed run is stopped with SIGKILL once two of them exist, and the
continuation reads the newest one and runs `upto` the same final step.
"""
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

import stlgen
from conftest import BUILD, HOST, ROOT, STEEL, header, lmp, read_dump

NSTEPS, EVERY = 3000, 500
SOLID = STEEL + " skr 2.01 strength j2 0.5 0.002 viscosity 0.6 0 hourglass 10"
DAMP = "damping 0.2"
FIXES = f"""
fix low all tlsph/die plane.stl translate 20 -20 -0.5 stiffness 80 friction 0.2 {DAMP}
fix top all tlsph/die plane.stl translate 20 -20 11.5 stiffness 80 friction 0.2 {DAMP} velocity 0 0 -10
fix reset all tlsph/reset up 0.06
fix sc all tlsph/selfcontact stiffness 80
fix int all tlsph/integrate
timestep 5e-5
compute en all tlsph/energy
thermo_style custom step f_top[3] f_top[6] f_top[10] f_low[10] f_reset[1] f_reset[2] f_reset[3] f_sc[3] c_en[*]
thermo_modify format float %.17g
thermo 500
"""
FINAL = """
write_dump all custom final.dump id x y z vx vy vz f_state[*] f_top[*] f_low[*] f_sc[*] &
    modify format float %.17g
print "GLOBAL $(f_top[3]:%.17g) $(f_top[6]:%.17g) $(f_top[10]:%.17g) $(f_low[3]:%.17g) &
$(f_low[10]:%.17g) $(f_reset[1]) $(f_reset[2]) $(f_reset[3]) $(f_sc[3]) &
$(c_en[1]:%.17g) $(c_en[2]:%.17g) $(c_en[3]:%.17g) $(c_en[4]:%.17g) $(c_en[5]:%.17g)"
"""
FULL = header(box="-2 10 -2 10 -2 16", region="0 7 0 7 0 11", coeff=SOLID) + FIXES + \
    f"restart {EVERY} rst.*\nrun {NSTEPS}\n" + FINAL
CONTINUE = """
read_restart {file}
neighbor 0.3 bin
comm_modify vel yes
fix state all tlsph/state
""" + FIXES + f"run {NSTEPS} upto\n" + FINAL


def globals_of(out):
    line = [l for l in out.splitlines() if l.startswith("GLOBAL ")][-1]
    return np.array([float(v) for v in line.split()[1:]])


def start(tmp_path):
    env = dict(os.environ, TLSPH_BUILD_DIR=str(BUILD))
    (tmp_path / "in.lmp").write_text(FULL)
    cmd = [str(ROOT / "tools" / "lmp"), "--host", HOST, "-in", "in.lmp", "-log", "log.lammps"]
    return subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def restart_steps(path):
    return sorted(int(p.name.split(".")[1]) for p in path.glob("rst.*"))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The uninterrupted run, and the same run killed and continued; both final states."""
    tmp_path = tmp_path_factory.mktemp("kill")
    ref, cut = tmp_path / "uninterrupted", tmp_path / "killed"
    for d in (ref, cut):
        d.mkdir()
        stlgen.write_ascii(d / "plane.stl", stlgen.plane(half=30.0, n=1, z=0.0))
    a_run = lmp(FULL, ref)
    assert restart_steps(ref) == list(range(EVERY, NSTEPS + 1, EVERY))

    # the same run, killed (SIGKILL to its process group) once two restart files exist;
    # 0.3 s after the second appears it is complete and the next one is far away
    p = start(cut)
    t0 = time.time()
    while len(restart_steps(cut)) < 2 and p.poll() is None and time.time() - t0 < 600:
        time.sleep(0.02)
    time.sleep(0.3)
    os.killpg(p.pid, signal.SIGKILL)
    rc = p.wait()
    assert rc == -signal.SIGKILL, f"the run ended by itself (rc {rc}) before it was killed"
    steps = restart_steps(cut)
    assert 2 <= len(steps) and steps[-1] < NSTEPS
    assert not (cut / "final.dump").exists()
    newest = steps[-1]
    b_run = lmp(CONTINUE.format(file=f"rst.{newest}"), cut)
    a, b = read_dump(ref / "final.dump"), read_dump(cut / "final.dump")
    return dict(a=a, b=b, ga=globals_of(a_run.out), gb=globals_of(b_run.out), newest=newest)


def rel_diff(a, b):
    """Largest difference of each column, relative to the column's largest magnitude."""
    return {c: np.abs(a[c] - b[c]).max() / max(np.abs(a[c]).max(), 1e-300) for c in a}


def test_scene_exercises_all_state(runs):
    a, ga = runs["a"], runs["ga"]
    nres, last = ga[5], ga[6]
    assert nres >= 2 and last > runs["newest"], (nres, last, runs["newest"])    # resets after the kill too
    assert a["f_state[12]"].max() > 0.01    # plastic
    assert a["f_state[24]"].min() >= 2    # every particle took part in the resets
    assert np.abs(a["f_top[1]"]).max() > 0 and a["f_top[4]"].sum() > 0    # friction, contact
    assert ga[2] > 0 and ga[0] > 10.0    # die work and press force


def test_continued_run_keeps_all_state(runs):
    # every per-atom column (positions, velocities, the 25 state columns, die and
    # self-contact columns) and the global counters agree with the uninterrupted run
    a, b, ga, gb = runs["a"], runs["b"], runs["ga"], runs["gb"]
    assert np.array_equal(a["id"], b["id"])
    worst = rel_diff(a, b)
    assert max(worst.values()) < 1e-6, {c: v for c, v in worst.items() if v >= 1e-6}
    assert np.array_equal(ga[5:9], gb[5:9])    # resets: count, last step, size; contact events
    np.testing.assert_allclose(gb[:5], ga[:5], rtol=1e-6)    # die forces, stroke, work
    np.testing.assert_allclose(gb[9:11], ga[9:11], rtol=1e-6)    # kinetic and elastic energy


@pytest.mark.xfail(strict=True, reason=(
    "setup of the continued run recomputes the forces that depend on velocity (die damping, "
    "the damping of sticking friction, artificial viscosity, the viscous hourglass form in "
    "plastic flow) with v(n+1), where the uninterrupted run used v(n+1/2); measured 1.4e-9 "
    "relative in x, 9e-8 in the worst column, after 1500-2000 steps (without those forces "
    "the setup's round-off alone grows to ~1e-11)"))
def test_continued_run_is_exact(runs):
    worst = rel_diff(runs["a"], runs["b"])
    assert max(worst.values()) <= 1e-12, {c: v for c, v in worst.items() if v > 1e-12}


@pytest.mark.xfail(strict=True, reason=(
    "compute tlsph/energy's plastic, viscous and hourglass work accumulate in the pair and are "
    "not written to restart files: they start again from 0 after read_restart (the die's "
    "contact work is restored), so the energy balance of a continued run does not close"))
def test_continued_run_keeps_dissipated_work(runs):
    np.testing.assert_allclose(runs["gb"][11:14], runs["ga"][11:14], rtol=1e-6)
