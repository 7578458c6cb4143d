"""Shared helpers of the TLSPH pytest suite.

Every test drives a stock LAMMPS host through tools/lmp (so MPI runs work the same way on
both hosts) and reads back what LAMMPS wrote: dump files, print/fix print files and logs.
The host comes from TLSPH_HOST (set by CTest), default pypi.
"""
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("TLSPH_ROOT", Path(__file__).resolve().parents[2]))
HOST = os.environ.get("TLSPH_HOST", "pypi")
BUILD = Path(os.environ.get("TLSPH_BUILD_DIR", ROOT / "build" / HOST))


class Run:
    """Result of one LAMMPS run: return code, combined output, working directory."""

    def __init__(self, rc, out, cwd):
        self.rc, self.out, self.cwd = rc, out, Path(cwd)

    def errors(self):
        return [l for l in self.out.splitlines() if l.startswith("ERROR")]

    def thermo(self):
        """Last thermo block of the log as a dict of numpy columns."""
        lines = self.out.splitlines()
        start = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
        head = lines[start].split()
        rows = []
        for l in lines[start + 1:]:
            parts = l.split()
            if len(parts) != len(head):
                break
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                break
        data = np.array(rows)
        return {h: data[:, k] for k, h in enumerate(head)}


def lmp(script, tmp_path, np_ranks=1, host=None, build=None, check=True, timeout=900,
        extra_args=()):
    """Write script to tmp_path/in.lmp and run it with tools/lmp; return a Run."""
    tmp_path = Path(tmp_path)
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "in.lmp").write_text(script)
    env = dict(os.environ)
    env["TLSPH_BUILD_DIR"] = str(build or (BUILD if (host or HOST) == HOST else
                                          ROOT / "build" / host))
    cmd = [str(ROOT / "tools" / "lmp"), "--host", host or HOST, "-np", str(np_ranks),
           "-in", "in.lmp", "-log", "log.lammps", *extra_args]
    p = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=timeout)
    run = Run(p.returncode, p.stdout + p.stderr, tmp_path)
    if check and p.returncode != 0:
        raise AssertionError(f"LAMMPS failed (rc {p.returncode}):\n" + run.out[-4000:])
    return run


def read_dump(path):
    """Last snapshot of a LAMMPS text dump as a dict column -> numpy array, sorted by id."""
    lines = Path(path).read_text().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[start + 1:] if l.strip()])
    order = np.argsort(data[:, cols.index("id")]) if "id" in cols else slice(None)
    data = data[order]
    return {c: data[:, k] for k, c in enumerate(cols)}


def align(a, b, keys):
    """b's rows reordered to match a's on the columns keys (e.g. initial positions):
    create_atoms numbers atoms differently on different rank counts."""
    def order(d):
        return np.lexsort([np.round(d[k], 9) for k in keys[::-1]])
    ia, ib = order(a), order(b)
    out_a = {c: v[ia] for c, v in a.items()}
    out_b = {c: v[ib] for c, v in b.items()}
    for k in keys:
        assert np.allclose(out_a[k], out_b[k]), "runs hold different particle sets"
    return out_a, out_b


def read_print(path):
    """Rows of numbers written by fix print / print (lines starting with # skipped)."""
    rows = [[float(v) for v in l.split()] for l in Path(path).read_text().splitlines()
            if l.strip() and not l.startswith("#")]
    return np.array(rows)


# a steel block in the paper's units: mm, ms, kg, kN, GPa (units si keeps them consistent)
STEEL = "rho0 7.7e-6 E 210 nu 0.3"


def header(dim=3, box="0 10 0 10 0 10", region=None, spacing=1.0, boundary="s s s",
           pair_args="", coeff=STEEL + " skr 2.01", state_args="", skin=0.3):
    """Common preamble: units, atom map, lattice block, TLSPH pair, state fix."""
    region = region or box
    lattice = "sq" if dim == 2 else "sc"
    return f"""
units si
dimension {dim}
boundary {boundary}
atom_style atomic
atom_modify map array
comm_modify vel yes
neighbor {skin} bin
lattice {lattice} {spacing}
region box block {box}
create_box 1 box
region body block {region}
create_atoms 1 region body
mass 1 {7.7e-6 * spacing ** dim}
pair_style tlsph {pair_args}
pair_coeff 1 1 {coeff}
fix state all tlsph/state {state_args}
"""


@pytest.fixture
def host():
    return HOST
