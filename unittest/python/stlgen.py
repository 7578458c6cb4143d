"""STL meshes for the die tests, written with numpy and struct (no mesh library needed).

A mesh is an (n, 3, 3) array: n triangles, three vertices each, counter-clockwise seen
from the side the facet normal points to.
"""
import struct

import numpy as np


def plane(half=20.0, n=2, z=0.0):
    """Square [-half, half]^2 in the plane z, split into n x n cells of two triangles."""
    xs = np.linspace(-half, half, n + 1)
    tris = []
    for i in range(n):
        for j in range(n):
            a, b = (xs[i], xs[j], z), (xs[i + 1], xs[j], z)
            c, d = (xs[i + 1], xs[j + 1], z), (xs[i], xs[j + 1], z)
            tris += [(a, b, c), (a, c, d)]
    return np.array(tris, dtype=float)


def cylinder(radius, half_length, segments, x0=0.0, z0=0.0):
    """Upper half of a faceted cylinder along y (axis at x0, z0), outward normals."""
    a = np.linspace(0.0, np.pi, segments + 1)
    pts = np.c_[x0 + radius * np.cos(a), z0 + radius * np.sin(a)]
    tris = []
    for (x1, z1), (x2, z2) in zip(pts[:-1], pts[1:]):
        p, q = (x1, -half_length, z1), (x2, -half_length, z2)
        r, t = (x2, half_length, z2), (x1, half_length, z1)
        tris += [(p, t, r), (p, r, q)]
    return np.array(tris, dtype=float)


def normals(tris):
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def ascii_text(tris, name="die", fmt="%.17g"):
    lines = [f"solid {name}"]
    for t, n in zip(tris, normals(tris)):
        lines.append("  facet normal " + " ".join(fmt % c for c in n))
        lines.append("    outer loop")
        lines += ["      vertex " + " ".join(fmt % c for c in v) for v in t]
        lines += ["    endloop", "  endfacet"]
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def write_ascii(path, tris, name="die"):
    with open(path, "w") as f:
        f.write(ascii_text(tris, name))


def binary_bytes(tris, header=b"binary STL written by stlgen"):
    out = [header.ljust(80, b" ")[:80], struct.pack("<I", len(tris))]
    for t, n in zip(tris, normals(tris)):
        out.append(struct.pack("<12fH", *n, *np.asarray(t).ravel(), 0))
    return b"".join(out)


def write_binary(path, tris, header=b"binary STL written by stlgen"):
    with open(path, "wb") as f:
        f.write(binary_bytes(tris, header))
