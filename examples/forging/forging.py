"""Shared tools of the forging examples (examples/forging/<case>/).

Dies are built as solids with the manifold3d CSG kernel (extrusions, revolutions,
booleans, level sets) and written as binary STL with trimesh; a die's *working surface*
(the faces the billet can touch) is cut out of the solid by a face filter, so die-fill
fractions count only the cavity. Nothing is tessellated by hand.

Also here: the inside test of a particle against a closed cavity (generalised winding
number), readers for the LAMMPS dump, the force-stroke CSV and the VTP die maps, and the
post-processing that writes the plot and summary.json. Used by run_case.py, render.py
and unittest/python/test_forging.py.
"""
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import manifold3d as mf
import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

# Paper Table 2 (material) and Table 4 (method) by case; l0 is the `paper` resolution.
STEEL_20C = dict(E=210.0, sigma_y=0.5, rho0=7.7e-6, nu=0.3, H=0.002)
STEEL_1000C = dict(E=9.0, sigma_y=0.023, rho0=7.7e-6, nu=0.3, H=0.002)
TABLE4 = {
    "yoke":     dict(q1=0.6, l0=0.3, Hg=10, skr=2.01, up=0.3, Ec=80.0, Hp=1.0),
    "pipe":     dict(q1=0.6, l0=0.2, Hg=10, skr=2.01, up=0.5, Ec=80.0, Hp=1.0),
    "fourarm":  dict(q1=1.0, l0=0.3, Hg=10, skr=2.01, up=0.4, Ec=80.0, Hp=0.8),
    "crank":    dict(q1=0.6, l0=0.4, Hg=10, skr=2.01, up=None, Ec=80.0, Hp=1.0),
}


# ----------------------------------------------------------------------------- meshes
def to_trimesh(solid):
    """A manifold3d.Manifold as a trimesh.Trimesh (vertices merged, outward normals)."""
    m = solid.to_mesh()
    return trimesh.Trimesh(np.asarray(m.vert_properties)[:, :3].astype(float),
                           np.asarray(m.tri_verts), process=True)


def revolve(profile_rz, segments=96):
    """Solid of revolution about z of a closed (r, z) profile (r >= 0)."""
    return mf.Manifold.revolve(mf.CrossSection([np.asarray(profile_rz, float)]),
                               circular_segments=segments)


def rounded_rect(lx, ly, r, segments=48):
    """Rectangle lx x ly centred at the origin with corner radius r (a CrossSection)."""
    core = mf.CrossSection.square((lx - 2 * r, ly - 2 * r), center=True)
    return core.offset(r, mf.JoinType.Round, circular_segments=segments)


def working_surface(solid, keep):
    """Faces of a solid (Manifold or Trimesh) for which keep(centroids, normals) is True,
    as an open trimesh surface: the part of a die that meets the billet."""
    tm = to_trimesh(solid) if isinstance(solid, mf.Manifold) else solid
    mask = np.asarray(keep(tm.triangles_center, tm.face_normals), bool)
    out = tm.submesh([np.nonzero(mask)[0]], append=True, repair=False)
    return out


def save_stl(mesh, path):
    """Binary STL (the format fix tlsph/die reads fastest)."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    mesh.export(str(path), file_type="stl")
    return Path(path)


def winding_number(mesh, points, chunk=4096):
    """Generalised winding number of a closed, outward-oriented triangle mesh at points:
    ~1 inside, ~0 outside (solid angles summed with van Oosterom-Strackee)."""
    tri = np.asarray(mesh.triangles)                      # (m, 3, 3)
    points = np.atleast_2d(np.asarray(points, float))
    w = np.empty(len(points))
    step = max(1, int(chunk * 2000 / max(len(tri), 1)))
    for s in range(0, len(points), step):
        p = points[s:s + step, None, None, :]
        a, b, c = (tri[None, :, k, :] - p[:, :, 0, :] for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
        det = np.einsum("...i,...i", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("...i,...i", a, b) * lc
               + np.einsum("...i,...i", b, c) * la + np.einsum("...i,...i", c, a) * lb)
        w[s:s + step] = np.arctan2(det, den).sum(axis=1) / (2 * np.pi)
    return w


def inside(mesh, points):
    return winding_number(mesh, points) > 0.5


# ------------------------------------------------------- 2d distance fields (plan views)
# For parts forged normal to their thickness (yoke, crank): the part is the level set
# half_thickness(x, y) - |z| >= 0, meshed by manifold3d's Manifold.level_set.
def box(x, y, cx, cy, hx, hy, r=0.0):
    """Signed distance (positive inside) to a rectangle centred at (cx, cy) with half
    sides hx, hy and corner radius r."""
    dx = abs(x - cx) - (hx - r)
    dy = abs(y - cy) - (hy - r)
    out = math.hypot(max(dx, 0.0), max(dy, 0.0))
    return r - (out + min(max(dx, dy), 0.0))


def circle(x, y, cx, cy, r):
    """Signed distance (positive inside) to a circle."""
    return r - math.hypot(x - cx, y - cy)


def smax(a, b, k):
    """Smooth maximum (a fillet of radius ~k where two features meet)."""
    h = max(k - abs(a - b), 0.0) / k
    return max(a, b) + 0.25 * h * h * k


def smin(a, b, k):
    return -smax(-a, -b, k)


def plate_part(half_thickness, bounds, edge=0.5):
    """Solid of a part forged normal to its thickness: |z| <= half_thickness(x, y)."""
    return mf.Manifold.level_set(lambda x, y, z: half_thickness(x, y) - abs(z), bounds, edge)


def plate_dies(part, land, depth, shifts):
    """Upper and lower dies of a part with its parting plane at z = 0: a die block of half
    extent land = (lx, ly) and the given depth minus the part, keeping the cavity and the
    flash lands (not the block's back and sides). shifts = {'lower': dz, 'upper': dz}
    places each die (the lands are shifts['upper'] - shifts['lower'] apart)."""
    lx, ly = land
    dies = {}
    for name, z0 in (("lower", -depth), ("upper", 0.0)):
        block = mf.Manifold.cube((2 * lx, 2 * ly, depth)).translate((-lx, -ly, z0))
        back = z0 + depth if name == "upper" else z0
        surf = working_surface(
            block - part, lambda c, n, back=back: (np.abs(c[:, 2] - back) > 1e-6)
            & (np.abs(c[:, 0]) < lx - 1e-6) & (np.abs(c[:, 1]) < ly - 1e-6))
        surf.apply_translation((0, 0, shifts[name]))
        dies[name] = surf
    return dies



def save_dies(dies, outdir):
    """Each die surface of {name: mesh} as outdir/name.stl."""
    for name, surf in dies.items():
        save_stl(surf, Path(outdir) / f"{name}.stl")
    return dies


def plate_flash_fraction(half_thickness, pos, l0):
    """Particles outside a plate part's outline (in plan view) at the end: the flash."""
    t = np.array([half_thickness(x, y) for x, y in pos[:, :2]])
    return float(np.mean(t < -0.5 * l0))


def plate_cavity_faces(half_thickness, centroids):
    """Faces of a plate part's die map inside the part outline (not the flash lands)."""
    return np.array([half_thickness(x, y) > 0.05 for x, y in centroids[:, :2]])


# ----------------------------------------------------------------------------- volume
def complete_kernel(pos, h, tol=0.03):
    """Particles whose kernel neighbourhood is complete (interior, away from free surfaces
    and dies): the Wendland-weighted centroid of the particles within the support h lies
    within tol h of the particle (a particle at a flat surface is about 0.3 h off)."""
    from ovito.data import CutoffNeighborFinder, DataCollection, Particles, SimulationCell
    lo, hi = pos.min(0) - h, pos.max(0) + h
    cell = SimulationCell(pbc=(False, False, False))
    m = np.zeros((3, 4))
    m[:, :3], m[:, 3] = np.diag(hi - lo), lo
    cell[...] = m
    dc = DataCollection()
    dc.objects.append(cell)
    parts = Particles()
    parts.create_property("Position", data=pos)
    dc.objects.append(parts)
    idx, delta = CutoffNeighborFinder(h, dc).find_all()
    w = wendland(np.linalg.norm(delta, axis=1), h)
    wsum = np.bincount(idx[:, 0], weights=w, minlength=len(pos)) + wendland(0.0, h)    # self
    moment = np.stack([np.bincount(idx[:, 0], weights=w * delta[:, k], minlength=len(pos))
                       for k in range(3)], axis=1)
    return np.linalg.norm(moment, axis=1) / (wsum * h) < tol


def volume_consistency(frame, l0, skr):
    """Volume balance of a dump frame: the density ratio of compute tlsph/density
    (column density_ratio) over the particles with a complete kernel (median, 95th
    percentile of |ratio - 1|, count), and the particles' total volume sum V_init det F
    over the initial volume (the lattice billets' particles have equal V_init)."""
    pos = np.c_[frame["x"], frame["y"], frame["z"]]
    inner = complete_kernel(pos, skr * l0)
    out = dict(interior_particles=int(inner.sum()))
    # density_ratio: against the initial lattice (includes the kernel's quadrature drift
    # under distortion); crowding: against the affinely moved neighbourhood (drift-free)
    for col in ("density_ratio", "crowding"):
        if col not in frame:
            continue
        r = frame[col][inner]
        out[f"{col}_median"] = round(float(np.median(r)), 4) if len(r) else None
        out[f"{col}_p95_abs_dev"] = (round(float(np.percentile(np.abs(r - 1), 95)), 4)
                                     if len(r) else None)
    out["volume_over_initial"] = round(float(np.mean(frame["detF"])), 5)
    return out


# ----------------------------------------------------------------------------- fill
def wendland(r, h):
    """Wendland C2 kernel in 3d with support radius h (pair tlsph's default kernel)."""
    q = r / h
    return np.where(q < 1.0, 21.0 / (2.0 * np.pi * h ** 3) * (1 - q) ** 4 * (1 + 4 * q), 0.0)


def volume_fraction(pos, vol, h, lo, hi, voxel):
    """The SPH volume fraction phi = sum_j V_j W(|x - x_j|, h) at the centres of the voxels
    of the box lo..hi: 1 inside the material, 1/2 at a flat free surface (half a particle
    spacing beyond the last layer), 0 outside. Returns phi and the voxel centres, both on
    the (nx, ny, nz) grid."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    n = np.maximum(np.ceil((hi - lo) / voxel).astype(int), 1)
    phi = np.zeros(int(np.prod(n)))
    base = np.floor((pos - lo) / voxel).astype(int)
    k = int(np.ceil(h / voxel))
    for off in np.stack(np.meshgrid(*[np.arange(-k, k + 1)] * 3, indexing="ij"), -1).reshape(-1, 3):
        idx = base + off
        ok = np.all((idx >= 0) & (idx < n), axis=1)
        w = wendland(np.linalg.norm(lo + (idx[ok] + 0.5) * voxel - pos[ok], axis=1), h)
        phi += np.bincount(np.ravel_multi_index(idx[ok].T, n), weights=vol[ok] * w,
                           minlength=phi.size)
    axes = [lo[d] + (np.arange(n[d]) + 0.5) * voxel for d in range(3)]
    return phi.reshape(n), np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)


def volumetric_fill(pos, vol, h, cavity, voxel):
    """Fill of a closed cavity: the share of its volume where the billet's SPH volume
    fraction is at least 1/2. cavity = (inside, lo, hi): inside(centres) takes the voxel
    centres on their (nx, ny, nz, 3) grid and says which lie in the cavity; lo, hi bound it.
    Returns the fill and the cavity's and the filled part's volumes (voxel resolution)."""
    inside, lo, hi = cavity
    phi, centres = volume_fraction(pos, vol, h, lo, hi, voxel)
    cav = inside(centres)
    filled = cav & (phi >= 0.5)
    return dict(volumetric_fill=round(float(filled.sum() / max(cav.sum(), 1)), 4),
                cavity_mm3=round(float(cav.sum() * voxel ** 3), 1),
                cavity_filled_mm3=round(float(filled.sum() * voxel ** 3), 1))


def plate_cavity(half_thickness, bounds, gap):
    """The closed impression of a plate part's dies (the dies shut to the flash gap):
    |z| <= t(x, y) + gap / 2 where the part has t(x, y) > 0, within bounds (x0, y0, z0,
    x1, y1, z1); for volumetric_fill."""
    def inside(c):
        t = np.vectorize(half_thickness)(c[:, :, 0, 0], c[:, :, 0, 1])[:, :, None]
        return (t > 0.0) & (np.abs(c[..., 2]) <= t + 0.5 * gap)
    return inside, np.asarray(bounds[:3], float), np.asarray(bounds[3:], float)


def solid_cavity(solid):
    """A closed cavity given as a manifold3d solid, for volumetric_fill: each layer of
    voxel centres is tested against the solid's cross-section at its height (a point is
    inside where it lies in an odd number of the section's contours)."""
    from matplotlib.path import Path as MPath

    def inside(c):
        out = np.zeros(c.shape[:3], bool)
        xy = c[:, :, 0, :2].reshape(-1, 2)
        for k in range(c.shape[2]):
            odd = np.zeros(len(xy), bool)
            for poly in solid.slice(float(c[0, 0, k, 2])).to_polygons():
                odd ^= MPath(np.asarray(poly)).contains_points(xy)
            out[:, :, k] = odd.reshape(c.shape[:2])
        return out
    lo, hi = solid.bounding_box()[:3], solid.bounding_box()[3:]
    return inside, np.asarray(lo, float), np.asarray(hi, float)


# ----------------------------------------------------------------------------- readers
def read_dump_frames(path):
    """All snapshots of a LAMMPS text dump: list of (step, dict column -> array)."""
    frames, lines = [], Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            j = i + 4
            while not lines[j].startswith("ITEM: ATOMS"):
                j += 1
            cols = lines[j].split()[2:]
            data = np.array([l.split() for l in lines[j + 1:j + 1 + n]], float).reshape(n, len(cols))
            order = np.argsort(data[:, cols.index("id")])
            frames.append((step, {c: data[order, k] for k, c in enumerate(cols)}))
            i = j + 1 + n
        else:
            i += 1
    return frames


MODELS = {1: "full", 2: "half", 4: "quarter", 8: "eighth"}    # by the copies of the model


def symmetry_planes(log_text):
    """The symmetry planes a run modelled, [(axis, coordinate), ...], from the fix
    tlsph/symmetry command its log echoes ([] for a whole part)."""
    for line in log_text.splitlines():
        w = line.split("#")[0].split()
        if len(w) > 4 and w[0] == "fix" and w[3] == "tlsph/symmetry":
            return [("xyz".index(w[k]), float(w[k + 1])) for k in range(4, len(w) - 1, 2)]
    return []


def unfold(frame, planes):
    """The whole part from a dump frame of a model cut on symmetry planes (fix
    tlsph/symmetry), planes = [(axis, coordinate), ...]: each plane adds the mirror copy of
    everything so far. Positions are reflected, the velocity component along the axis and
    the shear components with one index along it (sxy, exz, ...) change sign, the ellipsoid
    quaternion's vector components off the axis too (a mirrored grain is the grain rotated
    by M R M); scalars (det F, plastic strain, ...) are copied."""
    for axis, pos in planes:
        L = "xyz"[axis]
        copy = {}
        for c, v in frame.items():
            if c == L:
                copy[c] = 2.0 * pos - v
            elif c == "v" + L or (len(c) == 3 and c[0] in "se" and c[1:].count(L) == 1) or \
                    (c.startswith("quat") and c[4:] in "ijk" and c[4:] != "ijk"[axis]):
                copy[c] = -v
            else:
                copy[c] = v
        frame = {c: np.concatenate([frame[c], copy[c]]) for c in frame}
    return frame


def write_dump(path, frames):
    """Frames (step, dict column -> array) as a LAMMPS text dump OVITO reads (the box is
    the particles' extent; IDs renumbered 1..N, so unfolded copies keep distinct ones)."""
    with open(path, "w") as out:
        for step, fr in frames:
            cols = [c for c in fr if c != "id"]
            n = len(fr["x"])
            out.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\n"
                      "ITEM: BOX BOUNDS ss ss ss\n")
            for c in "xyz":
                out.write(f"{fr[c].min() - 1:.7g} {fr[c].max() + 1:.7g}\n")
            out.write("ITEM: ATOMS id " + " ".join(cols) + "\n")
            data = np.column_stack([np.arange(1, n + 1)] + [fr[c] for c in cols])
            np.savetxt(out, data, fmt=["%d"] + ["%.7g"] * len(cols))


def on_model_side(points, planes, frame):
    """Points on the modelled side of every symmetry plane (the side the particles of the
    frame lie on): the die facets a cut model can touch."""
    keep = np.ones(len(points), bool)
    for axis, pos in planes:
        side = np.sign(np.mean(frame["xyz"[axis]] - pos))
        keep &= side * (points[:, axis] - pos) > 0
    return keep


def read_csv(path):
    """force_stroke.csv as dict column -> array."""
    lines = [l for l in Path(path).read_text().splitlines() if l.strip()]
    head = lines[0].lstrip("#").strip().split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]], float)
    data = data.reshape(-1, len(head))
    return {h.strip(): data[:, k] for k, h in enumerate(head)}


def read_vtp(path):
    """A die map written by fix tlsph/die: points (n, 3), triangles (m, 3), cell data."""
    piece = next(ET.parse(path).getroot().iter("Piece"))

    def arrays(tag):
        el = piece.find(tag)
        return {} if el is None else {da.get("Name"): np.array(da.text.split(), float)
                                      for da in el.iter("DataArray")}

    pts = arrays("Points")["Points"].reshape(-1, 3)
    tris = arrays("Polys")["connectivity"].astype(int).reshape(-1, 3)
    return pts, tris, arrays("CellData")


def last_vtp(outdir, prefix):
    files = sorted(Path(outdir).glob(f"{prefix}.*.vtp"),
                   key=lambda p: int(re.findall(r"\.(\d+)\.vtp$", p.name)[0]))
    return files[-1] if files else None


def vtp_fill(path, cavity=None):
    """Filled area / area over the die faces (or the faces where cavity(centroids) holds);
    fix tlsph/die marks every face within a particle's contact distance as touched."""
    pts, tris, cells = read_vtp(path)
    t = pts[tris]
    cen = t.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    sel = np.ones(len(tris), bool) if cavity is None else np.asarray(cavity(cen), bool)
    filled = cells.get("Contact", np.zeros(len(tris))) > 0.5
    if not (area * sel).sum() > 0:
        return None    # no face selected (a die across a symmetry plane from the model)
    return float((area * (filled & sel)).sum() / (area * sel).sum())


def write_json(path, obj):
    Path(path).write_text(json.dumps(obj, indent=2, sort_keys=False) + "\n")
