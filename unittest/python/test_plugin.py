"""Foundation: the plugin loads into its host, lists its styles, refuses the other host,
and its state fix keeps per-atom data through MPI migration and restart files."""
import numpy as np

from conftest import HOST, ROOT, lmp, read_dump

STYLES = ["tlsph/state", "tlsph/integrate", "tlsph/stress", "tlsph/strain", "tlsph/defgrad",
          "tlsph/ellipsoid", "tlsph/hgerror", "tlsph/energy", "tlsph/density"]


def test_plugin_list_shows_styles(tmp_path):
    run = lmp("plugin list\n", tmp_path)
    for style in STYLES + ["tlsph"]:
        assert f"style {style}" in run.out.replace("style tlsph/", "style tlsph/") or \
            style in run.out, style
    assert "pair style plugin tlsph" in run.out


def test_explicit_plugin_load_works(tmp_path):
    # an input's own 'plugin load tlsphplugin.so' resolves through tools/lmp's library path
    run = lmp("plugin load tlsphplugin.so\nplugin list\n", tmp_path)
    assert "fix style plugin tlsph/state" in run.out
    assert not run.errors()


def test_other_host_refuses_with_clear_message(tmp_path):
    other = "debian" if HOST == "pypi" else "pypi"
    other_build = ROOT / "build" / other / "tlsphplugin.so"
    assert other_build.exists(), f"build the {other} plugin first (make build)"
    # this host's binary, the other host's plugin
    run = lmp("plugin list\n", tmp_path, build=other_build.parent, check=False)
    assert run.rc != 0
    err = "\n".join(run.errors())
    assert "tlsphplugin" in err and "was built for LAMMPS" in err
    assert ("20250204" in err) and ("20250722" in err), err
    assert "Open MPI" in err and "MPICH" in err


STATE_SCRIPT = """
units si
atom_style atomic
atom_modify map array
boundary p p p
lattice sc 1.0
region box block 0 6 0 6 0 6
create_box 1 box
create_atoms 1 box
mass 1 1.0
fix state all tlsph/state volume 0.5
velocity all create 300.0 4928459 dist gaussian
velocity all set 2.0 1.0 0.5 sum yes
pair_style zero 1.0
pair_coeff * *
neighbor 0.3 bin
fix nve all nve
timestep 0.05
"""


def test_state_follows_atoms_across_ranks_and_restart(tmp_path):
    # atoms drift through the periodic box and across the 2-rank boundary; each keeps the
    # reference position and volume it was created with
    script = STATE_SCRIPT + """
dump d0 all custom 1 start.dump id x y z f_state[1] f_state[2] f_state[3] f_state[4]
run 0
undump d0
run 200
write_restart mid.restart
dump d1 all custom 1 end.dump id x y z f_state[1] f_state[2] f_state[3] f_state[4]
run 0
"""
    lmp(script, tmp_path, np_ranks=2)
    start, end = read_dump(tmp_path / "start.dump"), read_dump(tmp_path / "end.dump")
    moved = np.hypot(end["x"] - start["x"], end["y"] - start["y"])
    assert np.median(moved) > 3.0    # most atoms crossed into the other rank's half
    for k, c in zip("xyz", ["f_state[1]", "f_state[2]", "f_state[3]"]):
        np.testing.assert_array_equal(end[c], start[k])
    np.testing.assert_array_equal(end["f_state[4]"], 0.5)

    # restart: a fresh run reads the file and re-issues the fix with the same ID
    restart = """
read_restart mid.restart
fix state all tlsph/state volume 0.5
dump d2 all custom 1 restarted.dump id x y z f_state[1] f_state[2] f_state[3] f_state[4]
run 0
"""
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "mid.restart").write_bytes((tmp_path / "mid.restart").read_bytes())
    lmp(restart, tmp_path / "r", np_ranks=1)
    again = read_dump(tmp_path / "r" / "restarted.dump")
    for c in ["f_state[1]", "f_state[2]", "f_state[3]", "f_state[4]"]:
        np.testing.assert_array_equal(again[c], end[c])
