"""The volumetric fill of the forging examples (examples/forging/forging.py): the share of
a closed cavity's volume where the billet's SPH volume fraction sum_j V_j W(|x - x_j|, h)
is at least 1/2. Oracles on synthetic cavities with known volumes: a cavity filled on
purpose reads at least 0.97, a corner left empty shows as its own volume, and a plate
impression's cavity volume is the exact one."""
import sys

import numpy as np

from conftest import ROOT

sys.path.insert(0, str(ROOT / "examples" / "forging"))
import forging as fg  # noqa: E402

H = 2.01    # support radius over the spacing, Table 4


def lattice(lo, hi):
    axes = [np.arange(a, b) + 0.5 for a, b in zip(lo, hi)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)


def box(L):
    return (lambda c: np.all((c >= 0) & (c <= L), axis=-1)), np.zeros(3), np.full(3, float(L))


def test_filled_box_reads_one_and_an_empty_corner_its_volume():
    pos = lattice((0, 0, 0), (10, 10, 10))    # a 10 mm cube of 1 mm particles
    full = fg.volumetric_fill(pos, np.ones(len(pos)), H, box(10), 0.25)
    assert full["cavity_mm3"] == 1000.0
    assert 0.97 <= full["volumetric_fill"] <= 1.0, full    # the kernel rounds edges and corners
    keep = ~np.all(pos < 4, axis=1)                          # a 4 mm corner left empty
    part = fg.volumetric_fill(pos[keep], np.ones(keep.sum()), H, box(10), 0.25)
    deficit = full["volumetric_fill"] - part["volumetric_fill"]
    assert abs(deficit - 0.064) < 0.004, (full, part)
    low = pos[:, 2] < 5                                      # the lower half only
    half = fg.volumetric_fill(pos[low], np.ones(low.sum()), H, box(10), 0.25)
    assert abs(half["volumetric_fill"] / full["volumetric_fill"] - 0.5) < 0.02, half


def test_plate_impression_volume_and_fill():
    # a 10 x 10 mm plate part 4 mm thick (t = 2), dies shut to a 1 mm flash gap: the closed
    # impression is 10 x 10 x 5 = 500 mm^3; a lattice of that shape fills it
    def t(x, y):
        return 2.0 if abs(x) < 5 and abs(y) < 5 else -1.0
    cavity = fg.plate_cavity(t, [-7, -7, -4, 7, 7, 4], 1.0)
    pos = lattice((-5, -5, -2.5), (5, 5, 2.5))
    r = fg.volumetric_fill(pos, np.ones(len(pos)), H, cavity, 0.25)
    assert abs(r["cavity_mm3"] - 500.0) < 5.0, r
    assert r["volumetric_fill"] >= 0.93, r
    thin = pos[np.abs(pos[:, 2]) < 1.5]          # 3 of its 5 layers: 60 % of the volume
    r3 = fg.volumetric_fill(thin, np.ones(len(thin)), H, cavity, 0.25)
    assert abs(r3["volumetric_fill"] / r["volumetric_fill"] - 0.6) < 0.05, (r, r3)


def test_solid_cavity_is_the_same_cavity():
    # a cavity given as a manifold3d solid, tested layer by layer against its sections: a
    # cube reads as the box above, a sphere of radius 5 voxelises to its volume
    pos = lattice((0, 0, 0), (10, 10, 10))
    cube = fg.solid_cavity(fg.mf.Manifold.cube((10.0, 10.0, 10.0)))
    r = fg.volumetric_fill(pos, np.ones(len(pos)), H, cube, 0.25)
    assert r == fg.volumetric_fill(pos, np.ones(len(pos)), H, box(10), 0.25), r
    sphere = fg.mf.Manifold.sphere(5.0, circular_segments=64)
    r = fg.volumetric_fill(pos - 5.0, np.ones(len(pos)), H, fg.solid_cavity(sphere), 0.25)
    assert abs(r["cavity_mm3"] / sphere.volume() - 1) < 0.01, (r, sphere.volume())
    assert r["volumetric_fill"] > 0.99, r      # the whole cube's particles cover the sphere
