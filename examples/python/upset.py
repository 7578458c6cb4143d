#!/usr/bin/env python3
"""Upsetting of a steel cylinder between two flat STL dies, driven from LAMMPS's Python module.

The plugin is loaded into the `lammps` Python module with `plugin load`, the scene is built
by commands, the run goes in chunks, and after each chunk the script reads, as numpy arrays:
the per-particle Cauchy stress (compute tlsph/stress), the cumulative logarithmic strain
(compute tlsph/strain log total), the plastic strain (compute tlsph/history plastic_strain)
and the die force (fix tlsph/die global vector: element 3 = press force, element 6 = die
displacement). At the end it plots the force against the stroke and a histogram of the
plastic strain into OUT/upset.png and writes the per-chunk numbers to OUT/upset.json.

Units (units si with a consistent set): mm, ms, kg, kN, GPa; velocity mm/ms = m/s. Steel
(E 210, nu 0.3, J2 sigma_y 0.5, H 0.002), radius 3 x height 6 mm at l0 0.75 mm (392
particles), upper die at 20 m/s, Coulomb friction 0.1, die loads at the particles' surface
points (surface yes); the default 1600 steps take about 2 s on one core.

  python upset.py --plugin /path/to/tlsphplugin.so --out out        # or TLSPH_BUILD_DIR=...
  mpiexec -n 2 python upset.py --out out                            # 2 MPI ranks
  python upset.py --steps 300 --chunk 100 --write-input in.upset    # also the plain input

On 2 ranks the module needs no mpi4py: lammps() without a communicator calls MPI_Init itself
and runs on MPI_COMM_WORLD. Per-rank arrays (extract_compute, extract_fix per-atom) hold the
rank's own particles; lmp.gather() collects all particles on every rank (ordered by atom ID).
"""
import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np
import lammps as lammps_pkg
from lammps import (LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR,
                    lammps)


def preload_wheel_mpi():
    """The lammps wheel's liblammps.so needs libmpi.so.12 of the mpich wheel, which lies in
    the virtual environment's lib/ and is not on its rpath: load it first (what
    LD_LIBRARY_PATH=$VENV/lib would do). Only for a lammps package inside this Python's
    prefix (the wheel); a source tree's module (the debian host) is left alone."""
    import ctypes
    libmpi = Path(sys.prefix) / "lib" / "libmpi.so.12"
    pkg = Path(lammps_pkg.__file__).resolve().parent
    if libmpi.is_file() and Path(sys.prefix).resolve() in pkg.parents:
        ctypes.CDLL(str(libmpi), mode=ctypes.RTLD_GLOBAL)


E, NU, RHO0, SIGMA_Y, H_HARD = 210.0, 0.3, 7.7e-6, 0.5, 0.002


def plane_stl(path, half=20.0, z=0.0):
    """ASCII STL of the square [-half, half]^2 in the plane z (two triangles, normal +z)."""
    a, b, c, d = (-half, -half, z), (half, -half, z), (half, half, z), (-half, half, z)
    lines = ["solid plane"]
    for tri in ((a, b, c), (a, c, d)):
        lines += ["  facet normal 0 0 1", "    outer loop"]
        lines += ["      vertex %.17g %.17g %.17g" % v for v in tri]
        lines += ["    endloop", "  endfacet"]
    Path(path).write_text("\n".join(lines + ["endsolid plane"]) + "\n")


def find_plugin(arg):
    """--plugin (a file or a folder) or $TLSPH_BUILD_DIR/tlsphplugin.so."""
    cand = arg or os.environ.get("TLSPH_BUILD_DIR")
    if not cand:
        sys.exit("upset.py: give --plugin PATH or set TLSPH_BUILD_DIR to the plugin's build folder")
    p = Path(cand)
    if p.is_dir():
        p = p / "tlsphplugin.so"
    if not p.is_file():
        sys.exit(f"upset.py: no plugin at {p}")
    return p.resolve()


def scene(a, stl):
    """The LAMMPS commands of the scene (no plugin load, no run)."""
    R, Hc, l0 = a.radius, a.height, a.l0
    return f"""
units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {0.4 * l0} bin
lattice sc {l0}
region box block {-R - 2} {R + 2} {-R - 2} {R + 2} -1 {Hc + 1} units box
create_box 1 box
region cyl cylinder z 0 0 {R} -0.01 {Hc - l0 + 0.01} units box
create_atoms 1 region cyl
displace_atoms all move 0 0 {l0 / 2} units box
mass 1 {RHO0 * l0 ** 3}
pair_style tlsph
pair_coeff 1 1 rho0 {RHO0} E {E} nu {NU} skr 2.01 strength j2 {SIGMA_Y} {H_HARD}
fix state all tlsph/state
fix low all tlsph/die {stl} stiffness 80 damping 0.5 friction {a.friction} surface {a.surface}
fix top all tlsph/die {stl} translate 0 0 {Hc} stiffness 80 damping 0.5 friction {a.friction} &
    surface {a.surface} velocity 0 0 -{a.speed} stroke {a.stroke}
fix int all tlsph/integrate cfl 0.3
compute stress all tlsph/stress
compute strain all tlsph/strain log total
compute hist all tlsph/history plastic_strain
thermo_style custom step time f_top[6] f_top[3] f_top[11]
thermo {a.chunk}
""".strip().splitlines()


# what the plain input prints after each chunk (the same numbers the Python side reads)
CHUNK_PRINT = 'print "CHUNK $(step) $(time:%.17g) $(f_top[6]:%.17g) $(f_top[3]:%.17g) $(f_low[3]:%.17g)"'


def parser():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plugin", help="tlsphplugin.so or its folder (default $TLSPH_BUILD_DIR)")
    ap.add_argument("--out", default="out-upset", help="output folder (PNG, JSON, STL)")
    ap.add_argument("--steps", type=int, default=1600, help="time steps in all")
    ap.add_argument("--chunk", type=int, default=50, help="time steps per run command")
    ap.add_argument("--radius", type=float, default=3.0, help="cylinder radius (mm)")
    ap.add_argument("--height", type=float, default=6.0, help="cylinder height (mm)")
    ap.add_argument("--l0", type=float, default=0.75, help="particle spacing (mm)")
    ap.add_argument("--speed", type=float, default=20.0, help="upper die speed (m/s)")
    ap.add_argument("--stroke", type=float, default=1.2, help="die travel limit (mm)")
    ap.add_argument("--friction", type=float, default=0.1, help="Coulomb friction coefficient")
    ap.add_argument("--surface", default="yes", choices=["yes", "no"],
                    help="die loads at the particles' surface points (fix tlsph/die surface)")
    ap.add_argument("--write-input", help="also write the commands as a plain LAMMPS input")
    ap.add_argument("--no-plot", action="store_true", help="skip the matplotlib figure")
    return ap


def main(argv=None):
    a = parser().parse_args(argv)

    out = Path(a.out).resolve()
    plugin = find_plugin(a.plugin)
    # every rank makes the folder and writes the same STL through an atomic rename, so no
    # rank can read a half-written mesh and no barrier (mpi4py) is needed
    out.mkdir(parents=True, exist_ok=True)
    tmp = out / f".plane.{os.getpid()}.stl"
    plane_stl(tmp)
    os.replace(tmp, out / "plane.stl")

    preload_wheel_mpi()
    lmp = lammps(cmdargs=["-nocite", "-log", str(out / "log.lammps"), "-screen", "none"])
    rank = lmp.extract_setting("world_rank")
    nprocs = lmp.extract_setting("world_size")
    lmp.command(f"plugin load {plugin}")
    if rank == 0:
        print(f"LAMMPS {lmp.version()} on {nprocs} rank(s), plugin {plugin}", flush=True)

    cmds = scene(a, out / "plane.stl")
    lmp.commands_list(cmds)

    if a.write_input and rank == 0:
        lines = [f"# written by examples/python/upset.py; run with tools/lmp -in {a.write_input}",
                 "# (tools/lmp preloads the plugin)"] + cmds
        for _ in range(a.steps // a.chunk):
            lines += [f"run {a.chunk} post no", CHUNK_PRINT]
        Path(a.write_input).write_text("\n".join(lines) + "\n")

    natoms = lmp.get_natoms()
    rows = []
    for k in range(a.steps // a.chunk):
        lmp.command(f"run {a.chunk} post no")
        step = lmp.extract_global("ntimestep")
        time = lmp.extract_global("atime")
        # die force: global vector of fix tlsph/die, 0-based index (element 3 = index 2)
        F_top = lmp.numpy.extract_fix("top", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 2)
        F_low = lmp.numpy.extract_fix("low", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 2)
        disp = lmp.numpy.extract_fix("top", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 5)
        ncontact = lmp.numpy.extract_fix("top", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 10)
        # per-atom arrays of this rank's particles
        stress = lmp.numpy.extract_compute("stress", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)   # (n, 8)
        strain = lmp.numpy.extract_compute("strain", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)   # (n, 7)
        ep = lmp.numpy.extract_compute("hist", LMP_STYLE_ATOM, LMP_TYPE_VECTOR)        # (n,)
        nlocal = lmp.extract_global("nlocal")
        contact = lmp.numpy.extract_fix("top", LMP_STYLE_ATOM, LMP_TYPE_ARRAY)          # (n, 4)
        # all particles on every rank (collective: every rank calls it)
        ep_all = np.ctypeslib.as_array(lmp.gather("c_hist", 1, 1))
        szz_all = np.ctypeslib.as_array(lmp.gather("c_stress", 1, 8)).reshape(natoms, 8)[:, 2]
        ezz_all = np.ctypeslib.as_array(lmp.gather("c_strain", 1, 7)).reshape(natoms, 7)[:, 2]
        fc_all = np.ctypeslib.as_array(lmp.gather("f_top", 1, 4)).reshape(natoms, 4)
        row = dict(step=int(step), time=float(time), stroke=float(-disp), force=float(F_top),
                   force_low=float(-F_low), ncontact=int(ncontact),
                   # the reaction on the die is minus the sum of its contact forces
                   contact_sum_z=float(-fc_all[:, 2].sum()),
                   local_contact_sum_z=float(-contact[:, 2].sum()),
                   nlocal=int(nlocal), stress_shape=list(stress.shape),
                   strain_shape=list(strain.shape), ep_shape=list(ep.shape),
                   local_vm_max=float(stress[:, 6].max()) if nlocal else 0.0,
                   szz_mean=float(szz_all.mean()), ezz_mean=float(ezz_all.mean()),
                   ep_mean=float(ep_all.mean()), ep_max=float(ep_all.max()))
        rows.append(row)
        if rank == 0:
            print(f"step {step:6d}  t {time:.5f} ms  stroke {row['stroke']:.4f} mm  "
                  f"F {row['force']:9.4f} kN (lower die {row['force_low']:9.4f})  "
                  f"contacts {row['ncontact']:4d}  mean ezz {row['ezz_mean']:+.4f}  "
                  f"eps_p mean {row['ep_mean']:.4f} max {row['ep_max']:.4f}", flush=True)

    if rank == 0:
        A0 = natoms / round(a.height / a.l0) * a.l0 ** 2
        result = dict(natoms=int(natoms), nprocs=int(nprocs), A0=A0, h0=a.height,
                      args=vars(a), chunks=rows, ep_final=ep_all.tolist())
        (out / "upset.json").write_text(json.dumps(result, indent=1))
        if not a.no_plot:
            plot(rows, ep_all, A0, a.height, a.friction, out / "upset.png")
            print(f"wrote {out / 'upset.png'} and {out / 'upset.json'}", flush=True)
    lmp.close()
    lmp.finalize()    # MPI_Finalize, also where lammps() called MPI_Init itself


def plot(rows, ep, A0, h0, mu, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = np.array([r["stroke"] for r in rows])
    F = np.array([r["force"] for r in rows])
    h = h0 - s
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(s, F, "o-", ms=3, label="upper die, f_top[3]")
    ok = s > 0.03 * h0
    A = A0 * h0 / h
    slab = (SIGMA_Y + H_HARD * np.log(h0 / h)) * A * (1 + mu * np.sqrt(4 * A / np.pi) / (3 * h))
    ax1.plot(s[ok], slab[ok], "--", label=rf"slab estimate, $\mu$ = {mu}")
    ax1.set_xlabel("stroke (mm)")
    ax1.set_ylabel("press force (kN)")
    ax1.legend()
    ax2.hist(ep, bins=30)
    ax2.set_xlabel("equivalent plastic strain")
    ax2.set_ylabel("particles")
    fig.tight_layout()
    fig.savefig(png, dpi=100)


if __name__ == "__main__":
    main()
