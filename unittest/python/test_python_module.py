"""The plugin driven from LAMMPS's Python module (examples/python/upset.py).

On the host under test (conftest's HOST): pypi = the lammps wheel's module in its venv;
debian = the Debian source tree's python/ module with its liblammps.so (PYTHONPATH and
LD_LIBRARY_PATH from hosts.env), skipped with the reason when either is missing. 1 and 2
MPI ranks; no mpi4py (lammps() then calls MPI_Init itself and runs on MPI_COMM_WORLD).

1. The upsetting example, shortened to 600 steps in chunks of 100 steps (about 0.8 s):
   - the die force read through extract_fix equals, to the last bit, what the plain input
     that the script writes prints when run by the stock lmp (tools/lmp) on the same ranks;
   - it equals minus the sum of the die's per-atom contact forces (lmp.gather), and on one
     rank the same sum from this rank's rows, within round-off (1e-12);
   - the arrays have the shapes of the doc pages: stress (nlocal, 8), strain (nlocal, 7),
     plastic strain (nlocal,); on 2 ranks rank 0 holds part of the particles;
   - 1 and 2 ranks give the same force within 1e-9 (measured 5.9e-14);
   - the force follows the slab estimate sigma A (1 + mu D / 3h) within 5 % from 4 %
     height reduction on (surface loads; measured 0.97-0.98).
2. Affine uniaxial extension of a 4^3 block (fix move variable, F = diag(lam, lam^-1/2,
   lam^-1/2) exactly) read through extract_compute after each 5-step chunk: in the elastic
   steps sigma_xx = 2G eps, sigma_yy = sigma_zz = -G eps, von Mises 3G eps, p = 0, the
   total log strain (eps, -eps/2, -eps/2), plastic strain 0; in the plastic ones the
   radial-return values, every particle, to 1e-9; the numpy arrays equal lmp.gather's.
3. lmp.numpy.extract_fix of fix tlsph/die's per-atom array equals its rows read through
   their pointers and lmp.gather's.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import BUILD, HOST, ROOT

CACHE = Path(os.environ.get("TLSPH_CACHE", Path.home() / ".cache" / "tlsph"))
EXAMPLE = ROOT / "examples" / "python" / "upset.py"
E, NU, SIG_Y = 210.0, 0.3, 0.5
G = E / (2 * (1 + NU))


def hosts_env():
    path = CACHE / "hosts.env"
    if not path.is_file():
        pytest.skip(f"no {path}: hosts not set up (make hosts)")
    env = {}
    for line in path.read_text().splitlines():
        if "=" in line and not line.startswith("#"):
            k, v = line.split("=", 1)
            env[k.strip()] = v.strip()
    return env


def python_host():
    """(python, environment, mpiexec argv) that run the lammps module of the host under test."""
    h = hosts_env()
    env = dict(os.environ, TLSPH_BUILD_DIR=str(BUILD), OMP_NUM_THREADS="1")
    env.pop("PYTHONPATH", None)
    if HOST == "pypi":
        python = h.get("PYPI_PYTHON", "")
        if not Path(python).is_file():
            pytest.skip(f"pypi host: no venv python '{python}'")
        return python, env, [h["PYPI_MPIEXEC"]]
    if HOST == "debian":
        pypath, libdir = h.get("DEBIAN_PYTHONPATH", ""), h.get("DEBIAN_LIBDIR", "")
        if not (Path(pypath) / "lammps" / "core.py").is_file():
            pytest.skip(f"debian host: no Python module (lammps/core.py) under '{pypath}'")
        if not (Path(libdir) / "liblammps.so").is_file():
            pytest.skip(f"debian host: no shared library liblammps.so in '{libdir}' "
                        "(the build needs BUILD_SHARED_LIBS=on)")
        env["PYTHONPATH"] = pypath
        env["LD_LIBRARY_PATH"] = libdir + (":" + os.environ["LD_LIBRARY_PATH"]
                                           if os.environ.get("LD_LIBRARY_PATH") else "")
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_rmaps_base_oversubscribe="1")
        # any Python with numpy: the one running the tests
        return sys.executable, env, h.get("DEBIAN_MPIEXEC", "mpirun").split()
    pytest.skip(f"host '{HOST}' has no known Python module")


def run_python(args, cwd, ranks):
    python, env, mpiexec = python_host()
    cmd = [python, *map(str, args)]
    if ranks > 1:
        cmd = [*mpiexec, "-n", str(ranks), *cmd]
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"rc {p.returncode}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    return p.stdout


def run_upset(tmp_path, ranks, steps=600, chunk=100):
    out = tmp_path / f"np{ranks}"
    stdout = run_python([EXAMPLE, "--out", out, "--steps", steps, "--chunk", chunk,
                         "--no-plot", "--write-input", out / "in.upset"], tmp_path, ranks)
    want = {"pypi": "LAMMPS 20250722", "debian": "LAMMPS 20250204"}.get(HOST)
    assert want is None or want in stdout, stdout    # the host's own module and library
    return json.loads((out / "upset.json").read_text()), out


@pytest.fixture(scope="module")
def upset_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("upset")
    return {n: run_upset(tmp, n) for n in (1, 2)}


@pytest.mark.parametrize("ranks", [1, 2])
def test_die_force_matches_plain_lmp_run_and_contact_sum(upset_runs, ranks):
    res, out = upset_runs[ranks]
    rows = res["chunks"]
    assert res["nprocs"] == ranks and [r["step"] for r in rows] == [100, 200, 300, 400, 500, 600]
    # the same input through the host's stock lmp: identical numbers
    env = dict(os.environ, TLSPH_BUILD_DIR=str(BUILD))
    p = subprocess.run([str(ROOT / "tools" / "lmp"), "--host", HOST, "-np", str(ranks),
                        "-in", "in.upset", "-log", "none"], cwd=out, env=env,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    plain = np.array([[float(v) for v in l.split()[1:]] for l in p.stdout.splitlines()
                      if l.startswith("CHUNK")])
    assert plain.shape == (6, 5)
    py = np.array([[r["step"], r["time"], -r["stroke"], r["force"], -r["force_low"]]
                   for r in rows])
    np.testing.assert_allclose(py, plain, rtol=1e-13, atol=0)
    # the reaction is minus the sum of the per-atom contact forces
    F = np.array([r["force"] for r in rows])
    np.testing.assert_allclose(F, [r["contact_sum_z"] for r in rows], rtol=1e-12)
    assert np.all(F > 10.0)    # in contact and loaded (about sigma_y A0 = 13.8 kN)
    assert all(r["ncontact"] == 49 for r in rows)    # the whole top layer
    natoms = res["natoms"]
    assert natoms == 49 * 8
    for r in rows:
        n = r["nlocal"]
        assert r["stress_shape"] == [n, 8] and r["strain_shape"] == [n, 7] and r["ep_shape"] == [n]
        if ranks == 1:
            assert n == natoms
            assert r["local_contact_sum_z"] == pytest.approx(r["force"], rel=1e-12)
        else:
            assert 0 < n < natoms


def test_one_and_two_ranks_agree(upset_runs):
    one, two = (upset_runs[n][0]["chunks"] for n in (1, 2))
    for key in ("force", "force_low", "stroke", "ep_max", "szz_mean", "ezz_mean"):
        np.testing.assert_allclose([r[key] for r in two], [r[key] for r in one], rtol=1e-9,
                                   err_msg=key)


def test_force_follows_the_slab_estimate(upset_runs):
    res = upset_runs[1][0]
    A0, h0, mu = res["A0"], res["h0"], res["args"]["friction"]
    assert A0 == pytest.approx(49 * 0.75 ** 2)
    for r in res["chunks"]:
        h = h0 - r["stroke"]
        if 1 - h / h0 < 0.04:
            continue
        A = A0 * h0 / h
        slab = (SIG_Y + 0.002 * np.log(h0 / h)) * A * (1 + mu * np.sqrt(4 * A / np.pi) / (3 * h))
        assert abs(r["force"] / slab - 1) < 0.05, (r["step"], r["force"], slab)
        assert r["ep_mean"] > 0.02 and r["szz_mean"] < -0.4    # plastic, in compression


DRIVER = r'''
import json, sys
from pathlib import Path
import numpy as np
sys.path.insert(0, sys.argv[1])
import upset
from lammps import lammps, LMP_STYLE_ATOM, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR
mode, plugin, out = sys.argv[2], sys.argv[3], Path(sys.argv[4])
upset.preload_wheel_mpi()
lmp = lammps(cmdargs=["-nocite", "-log", "none", "-screen", "none"])
rank = lmp.extract_setting("world_rank")
lmp.command("plugin load " + plugin)
natoms_of = lambda: lmp.get_natoms()


def local_ids():
    n = lmp.extract_global("nlocal")
    return lmp.numpy.extract_atom("id")[:n].astype(int)


def gathered(name, ncols):
    a = np.ctypeslib.as_array(lmp.gather(name, 1, ncols))
    return a.reshape(natoms_of(), ncols) if ncols > 1 else a


res = []
if mode == "affine":
    lmp.commands_string("""
units si
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor 0.3 bin
lattice sc 1.0
region box block -0.5 3.5 -0.5 3.5 -0.5 3.5
create_box 1 box
create_atoms 1 box
mass 1 7.7e-6
pair_style tlsph
pair_coeff 1 1 rho0 7.7e-6 E 210 nu 0.3 skr 2.01 strength j2 0.5 2.0
fix state all tlsph/state
fix X0 all store/state 0 x y z
variable lam equal exp(time)
variable dx atom f_X0[1]*(v_lam-1)
variable dy atom f_X0[2]*(1/sqrt(v_lam)-1)
variable dz atom f_X0[3]*(1/sqrt(v_lam)-1)
variable vx atom f_X0[1]*v_lam
variable vy atom -0.5*f_X0[2]/sqrt(v_lam)
variable vz atom -0.5*f_X0[3]/sqrt(v_lam)
fix mv all move variable v_dx v_dy v_dz v_vx v_vy v_vz
timestep 1e-4
compute st all tlsph/stress
compute e all tlsph/strain log total
compute h all tlsph/history plastic_strain
""")
    for k in range(12):
        lmp.command("run 5 post no")
        s = lmp.numpy.extract_compute("st", LMP_STYLE_ATOM, LMP_TYPE_ARRAY).copy()
        e = lmp.numpy.extract_compute("e", LMP_STYLE_ATOM, LMP_TYPE_ARRAY).copy()
        ep = lmp.numpy.extract_compute("h", LMP_STYLE_ATOM, LMP_TYPE_VECTOR).copy()
        ids = local_ids() - 1
        same = (np.array_equal(s, gathered("c_st", 8)[ids]) and
                np.array_equal(e, gathered("c_e", 7)[ids]) and
                np.array_equal(ep, gathered("c_h", 1)[ids]))
        res.append(dict(t=lmp.extract_global("atime"), s=s.tolist(), e=e.tolist(),
                        ep=ep.tolist(), same_as_gather=bool(same)))
elif mode == "diearray":
    a = upset.parser().parse_args(["--steps", "100"])
    upset.plane_stl(out / "plane.stl")
    lmp.commands_list(upset.scene(a, out / "plane.stl"))
    lmp.command("run 100 post no")
    n = lmp.extract_global("nlocal")
    ptr = lmp.extract_fix("top", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)    # through the row pointers
    rows = np.array([ptr[i][0:4] for i in range(n)], dtype=float).reshape(n, 4)
    wrapped = lmp.numpy.extract_fix("top", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)
    ids = local_ids() - 1
    res = dict(rows_vs_gather=float(np.abs(rows - gathered("f_top", 4)[ids]).max()),
               numpy_vs_rows=float(np.abs(np.asarray(wrapped)[:, :4] - rows).max()),
               in_contact=int(rows[:, 3].sum()))
(out / f"rank{rank}.json").write_text(json.dumps(res))
lmp.close()
lmp.finalize()
'''


def run_driver(tmp_path, mode, ranks):
    (tmp_path / "driver.py").write_text(DRIVER)
    run_python([tmp_path / "driver.py", EXAMPLE.parent, mode, BUILD / "tlsphplugin.so", tmp_path],
               tmp_path, ranks)
    return [json.loads((tmp_path / f"rank{r}.json").read_text()) for r in range(ranks)]


@pytest.mark.parametrize("ranks", [1, 2])
def test_affine_stress_strain_and_plastic_strain_through_numpy(tmp_path, ranks):
    per_rank = run_driver(tmp_path, "affine", ranks)
    counts = [len(chunks[0]["ep"]) for chunks in per_rank]
    assert sum(counts) == 64 and all(c > 0 for c in counts)
    H = 2.0
    n_elastic = n_plastic = 0
    for chunks in per_rank:
        for c in chunks:
            assert c["same_as_gather"]
            eps = c["t"]    # rate 1 / ms
            s, e, ep = np.array(c["s"]), np.array(c["e"]), np.array(c["ep"])
            assert s.shape == (len(ep), 8) and e.shape == (len(ep), 7)
            ep_exact = max(eps - SIG_Y / (3 * G), 0.0) / (1 + H / (3 * G))
            vm = SIG_Y + H * ep_exact if ep_exact > 0 else 3 * G * eps
            n_plastic += ep_exact > 0
            n_elastic += ep_exact == 0
            want_s = np.array([2 / 3 * vm, -vm / 3, -vm / 3, 0, 0, 0, vm, 0])
            np.testing.assert_allclose(s, np.broadcast_to(want_s, s.shape), rtol=1e-9, atol=1e-10)
            want_e = np.array([eps, -eps / 2, -eps / 2, 0, 0, 0, eps])
            np.testing.assert_allclose(e, np.broadcast_to(want_e, e.shape), rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(ep, ep_exact, rtol=1e-9, atol=1e-12)
            if ep_exact == 0:    # an elastic step: sigma_xx = 2 G eps exactly
                np.testing.assert_allclose(s[:, 0], 2 * G * eps, rtol=1e-9)
    assert n_elastic >= 4 * ranks and n_plastic >= 4 * ranks


@pytest.fixture(scope="module")
def die_array(tmp_path_factory):
    return run_driver(tmp_path_factory.mktemp("diearray"), "diearray", 1)[0]


def test_die_per_atom_rows_match_gather(die_array):
    # the upper die's per-atom array read row by row equals lmp.gather's (top layer in contact)
    assert die_array["in_contact"] == 49 and die_array["rows_vs_gather"] == 0.0, die_array


def test_numpy_extract_fix_of_the_die_per_atom_array(die_array):
    # the numpy wrapper takes the rows as contiguous with size_peratom_cols values: fix
    # tlsph/die keeps its 4 output columns in an array of their own, so its numpy view is
    # the same as its rows (it was misaligned from row 2 on while the rows held all 10
    # internal columns)
    assert die_array["numpy_vs_rows"] == 0.0, die_array
