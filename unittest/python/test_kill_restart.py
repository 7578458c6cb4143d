"""A run killed in the middle (SIGKILL, no clean-up) and continued from its newest
periodic restart file reaches the same final state as the uninterrupted run.

The scene exercises all the state that must survive: a steel block pressed between two
STL dies with friction (die displacement, contact work, per-atom friction history), J2
plasticity (unrotated stress, plastic strain), displacement-triggered reference resets
(reference configuration, cumulative F, partners rebuilt, reset counters), self-contact
(event count) and the energy terms of compute tlsph/energy. `restart 500 rst.*` writes
the periodic files; the killed run is stopped with SIGKILL once two of them exist, and the
continuation reads the newest one and runs `upto` the same final step.

Forces that depend on velocity (die damping and sticking friction, artificial viscosity,
the viscous hourglass form) were computed in the step with v(n+1/2); the continuation's
setup would recompute them with v(n+1). fix tlsph/integrate writes the step's forces (and
the CFL limit) to the restart file and kicks the first step after read_restart with them,
so the continued run matches to round-off: LAMMPS's setup sorts the atoms, the summation
order changes, and that alone grows to ~1e-12 in the worst column (3e-11 in this scene
without the velocity-dependent forces). Before, the worst column differed by 9e-8.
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
$(c_en[1]:%.17g) $(c_en[2]:%.17g) $(c_en[3]:%.17g) $(c_en[4]:%.17g) $(c_en[5]:%.17g) &
$(f_top[14]:%.17g) $(f_low[14]:%.17g) $(f_top[16]:%.17g) $(f_sc[5]:%.17g) $(c_en[6]:%.17g)"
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

    # the same run, killed (SIGKILL to its process group) once two restart files exist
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
    # the newest file the run finished writing: on a fast machine the kill can land while
    # a later one is being written (LAMMPS refuses that one as incomplete); a complete one
    # has the size of the uninterrupted run's file of the same step
    done = [n for n in steps
            if (cut / f"rst.{n}").stat().st_size == (ref / f"rst.{n}").stat().st_size]
    assert done and done[-1] >= steps[-2], (steps, done)
    newest = done[-1]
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


def test_continued_run_is_exact(runs):
    # positions to 1e-12, every column to 1e-10 (measured: 1e-16 to 5e-12 depending on the
    # restart step; 9e-8 before the stored forces); die force and stroke, kinetic and
    # elastic energy to 1e-12
    a, b, ga, gb = runs["a"], runs["b"], runs["ga"], runs["gb"]
    worst = rel_diff(a, b)
    assert max(worst[c] for c in ("x", "y", "z")) <= 1e-12, worst
    assert max(worst.values()) <= 1e-10, {c: v for c, v in worst.items() if v > 1e-10}
    np.testing.assert_allclose(gb[[0, 1, 3]], ga[[0, 1, 3]], rtol=1e-12)
    np.testing.assert_allclose(gb[9:11], ga[9:11], rtol=1e-12)


def test_continued_run_keeps_dissipated_work(runs):
    # plastic, viscous and hourglass work continue from the restart file (fix tlsph/state);
    # without it they start again from 0 (26 % short at the end)
    ga, gb = runs["ga"], runs["gb"]
    np.testing.assert_allclose(gb[11:14], ga[11:14], rtol=1e-10)


def test_continued_run_tallies_are_exact(runs):
    # the trapezoid rules of the hourglass and die work continue from the last step's forces
    # (pair tlsph keeps the per-bond hourglass force through setup, fix tlsph/die writes its
    # total force to the restart file): before, 3e-8 to 2e-7 and 6e-11 to 3e-10 relative
    ga, gb = runs["ga"], runs["gb"]
    np.testing.assert_allclose(gb[[2, 4, 13]], ga[[2, 4, 13]], rtol=1e-12)
    # the dies' contact energies and friction work and the self-contact energy too
    np.testing.assert_allclose(gb[14:18], ga[14:18], rtol=1e-12)


def test_energy_balance_closes(runs):
    # work of both dies = billet energy (kinetic, elastic, plastic, viscous, hourglass)
    # + the energy the die and self contacts took up; the block starts at rest
    g = runs["ga"]
    work, contact, billet = g[2] + g[4], g[14] + g[15] + g[17], g[18]
    assert g[16] > 0 and contact > 0.01 * work    # friction and contact took their part
    assert abs(work - contact - billet) < 2e-3 * work, (work - contact - billet) / work    # measured 1.7e-5


CFL_FULL = FULL.replace("fix int all tlsph/integrate", "fix int all tlsph/integrate cfl 0.3")
CFL_CONTINUE = CONTINUE.replace("fix int all tlsph/integrate", "fix int all tlsph/integrate cfl 0.3")
CFL_TIME = 'print "TIME $(f_int[1]:%.17g) $(f_int[2]:%.17g)"\n'


def times_of(out):
    """Time step and elapsed simulated time (fix tlsph/integrate) at the end."""
    line = [l for l in out.splitlines() if l.startswith("TIME ")][-1]
    return np.array([float(v) for v in line.split()[1:]])


def test_continued_cfl_run_is_exact_on_2_ranks(tmp_path):
    # the CFL limit of the step (from |v(n+1/2)|) is in the restart file too, so the
    # continued run takes the same time steps; continued from rst.1500 of the run itself
    ref, cut = tmp_path / "uninterrupted", tmp_path / "continued"
    for d in (ref, cut):
        d.mkdir()
        stlgen.write_ascii(d / "plane.stl", stlgen.plane(half=30.0, n=1, z=0.0))
    a_run = lmp(CFL_FULL + CFL_TIME, ref, np_ranks=2)
    (cut / "rst.1500").write_bytes((ref / "rst.1500").read_bytes())
    b_run = lmp(CFL_CONTINUE.format(file="rst.1500") + CFL_TIME, cut, np_ranks=2)
    worst = rel_diff(read_dump(ref / "final.dump"), read_dump(cut / "final.dump"))
    assert max(worst[c] for c in ("x", "y", "z")) <= 1e-12, worst
    assert max(worst.values()) <= 1e-10, {c: v for c, v in worst.items() if v > 1e-10}
    np.testing.assert_allclose(times_of(b_run.out), times_of(a_run.out), rtol=1e-14)
    ga, gb = globals_of(a_run.out), globals_of(b_run.out)
    assert gb[1] == pytest.approx(ga[1], rel=1e-13)    # die stroke
