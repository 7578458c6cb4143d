"""Seamless pipe by reverse (backward) extrusion, paper section 2.2.2 and Fig. 12.

A cylindrical steel billet sits in a cup-shaped container (the outer of the two concentric
die cylinders, open at the top). The punch (the inner cylinder, with a 1 mm nose radius)
moves down the common axis; the material under it is pushed outward and flows back up
through the annulus between punch and container, forming a cup (a pipe with a bottom).

Dimensions (mm):
  container inner diameter 20, cavity depth 25 (the part's outer height)
  punch diameter 14, nose radius 1          -> pipe wall 3 mm, outer/inner diameter 20/14
  punch land 2 mm (above the nose), shank relieved by 0.5 mm in radius behind it (a 45
  degree step), as backward-extrusion punches are made: the cup's inner wall leaves the
  punch behind the land instead of sliding along the whole shank
  billet diameter 20 (minus a 0.05 mm clearance), height 15   (volume 4712 mm^3)
  stroke 11 mm                              -> bottom thickness 4 mm
The part (the cup of height 25 with a 4 mm bottom) holds 4621 mm^3: the billet is 2 %
larger, and what rises above the container rim at the end is counted as flash.

Quasi-static acceleration: punch speed 20 m/s (a press does 0.01-1 m/s), reached by a
uniform acceleration over the first 0.5 mm (RAMP); no mass scaling. The confined billet
hardly moves as a body, so KE/IE stays below 3 % from 5 % of the stroke after contact on,
and below 0.5 % from 2 mm except in the reset blow-ups (doc/forging.md) (target < 5 %).
KE/IE is measured as in doc/forging.md: the maximum of kinetic over internal (elastic +
plastic) energy over the force-stroke rows from 5 % of the stroke after the press first
touches the billet to the end (summary.json `ke_ie_max_after_contact`).
"""
import json
from pathlib import Path

import numpy as np

import forging as fg

NAME = "pipe"
TITLE = "Seamless pipe by reverse extrusion"
MATERIAL = fg.STEEL_20C
PARAMS = fg.TABLE4["pipe"]
# quick: 19 particle layers over the billet height (15.2 mm), 3.75 across the pipe wall
RES = {"quick": 0.8, "paper": PARAMS["l0"], "test": 1.0}

RC, HC = 10.0, 25.0          # container inner radius, cavity depth
RP, RNOSE = 7.0, 1.0         # punch radius, nose radius
LAND, RELIEF = 2.0, 0.5      # punch land above the nose, radial relief of the shank behind it
HB = 15.0                    # billet height
STROKE = 11.0                # punch travel
LP = 40.0                    # punch length
GAP = 0.05                   # clearance of the billet in the container
SPEED = 20.0                 # punch speed (m/s), see the docstring (quasi-static check)
RAMP = 0.5                   # uniform acceleration to SPEED over the first RAMP mm
PRESS = "punch"              # the die whose reaction is the press force
DIES = {"container": "fixed", "punch": "press"}
FILL_DIES = ["container"]    # dies whose cavity surface must fill
AXIS = 2                     # press axis (z); force and stroke are along it
SECTION = dict(normal=(0, 1, 0), distance=0.0)   # render: the x-z mid-plane
VIEW = dict(dir=(0, 1, 0), up=(0, 0, 1))


def vars_for(l0):
    """Index variables passed to the LAMMPS input (lattice-aligned billet)."""
    layers = int(round(HB / l0))
    return dict(l0=l0, RC=RC, HB=layers * l0, RB=RC - 0.5 * l0 - GAP, stroke=STROKE,
                vmax=SPEED, ramp=RAMP, gap=GAP)


def make_dies(outdir, l0):
    """Write container.stl (inner wall + bottom) and punch.stl (nose, land and shank),
    placed where the run starts: container bottom at z = 0, punch nose touching the
    billet top. Returns {die: trimesh} of the working surfaces."""
    hb = vars_for(l0)["HB"]
    container = container_surface()
    # punch: revolve the (r, z) profile: a quarter-circle nose, the land, a 45 degree step
    # to the relieved shank
    a = np.linspace(0, np.pi / 2, 9)
    nose = np.c_[RP - RNOSE + RNOSE * np.sin(a), RNOSE - RNOSE * np.cos(a)]
    zl = RNOSE + LAND
    profile = np.vstack([[0, 0], nose, [RP, zl], [RP - RELIEF, zl + RELIEF],
                         [RP - RELIEF, LP], [0, LP]])
    punch = fg.revolve(profile, segments=96).translate((0, 0, hb + 2 * GAP))
    punch = fg.to_trimesh(punch)
    fg.save_stl(container, outdir / "container.stl")
    fg.save_stl(punch, outdir / "punch.stl")
    return {"container": container, "punch": punch}


def container_surface(segments=128, facet=2.0):
    """The container's working surface, its normals into the cavity: the wall a
    segments-gon of radius RC in rows at most facet high, the bottom in rings facet apart
    (about facet x 1 mm facets, the outer ring the wall's). The die map (and so the die-fill
    fraction) has the resolution of these facets, and a particle's contact search finds a
    few of them (a mesh refined in every direction gives it tens, each costing it time)."""
    rows = int(np.ceil(HC / facet))
    rings = int(np.ceil(RC / facet))
    verts, faces = [[0.0, 0.0, 0.0]], []
    ring = [0]    # vertex indices of the previous ring (the centre)
    for k in range(1, rings + 1):
        r = RC * k / rings
        n = segments if k == rings else max(6, int(np.ceil(2 * np.pi * r / 1.0)))
        a = 2 * np.pi * np.arange(n) / n
        cur = list(range(len(verts), len(verts) + n))
        verts += np.c_[r * np.cos(a), r * np.sin(a), np.zeros(n)].tolist()
        # zip the two rings by angle: always advance along the one whose next vertex
        # comes first (from the centre, along the new ring only)
        m = len(ring)
        pa = 2 * np.pi * np.arange(m + 1) / m
        pb = np.r_[a, 2 * np.pi]
        i, j = (m if m == 1 else 0), 0
        while i < m or j < n:
            if i < m and (j == n or pa[i + 1] <= pb[j + 1]):
                faces.append([ring[i], cur[j % n], ring[(i + 1) % m]])
                i += 1
            else:
                faces.append([ring[i % m], cur[j], cur[(j + 1) % n]])
                j += 1
        ring = cur
    for row in range(1, rows + 1):    # the wall, row by row up from the bottom's outer ring
        z = HC * row / rows
        cur = list(range(len(verts), len(verts) + segments))
        verts += np.c_[RC * np.cos(a), RC * np.sin(a), np.full(segments, z)].tolist()
        for j in range(segments):
            b0, b1, t0, t1 = ring[j], ring[(j + 1) % segments], cur[j], cur[(j + 1) % segments]
            faces += [[b0, t1, b1], [b0, t0, t1]]
        ring = cur
    return fg.trimesh.Trimesh(np.array(verts), np.array(faces), process=False)


def flash_fraction(pos, l0):
    """Particles outside the container cavity (above its rim) at the end: the flash.
    Inside test: winding number of the closed cavity cylinder."""
    cavity = fg.to_trimesh(fg.mf.Manifold.cylinder(HC, RC + 0.5 * l0, circular_segments=64)
                           .translate((0, 0, -0.5 * l0)))
    return 1.0 - float(fg.inside(cavity, pos).mean())


def shape_check(frame, l0, stroke_done):
    """Cup height against volume conservation. The particles' volume (sum V_init det F)
    fills the container below the punch face (the bottom, its thickness the face's height),
    the ring beside the nose fillet and then the annulus between punch and container: that
    gives the wall height a volume-conserving billet reaches. Measured: the wall top, the
    median over 36 sectors of the highest particle centre in each, plus l0/2."""
    vol = l0 ** 3 * float(np.sum(frame["detF"]))
    t = vars_for(l0)["HB"] + 2 * GAP - stroke_done      # punch face above the container bottom
    y = np.linspace(0.0, RNOSE, 201)
    r_nose = RP - RNOSE + np.sqrt(np.maximum(RNOSE ** 2 - (RNOSE - y) ** 2, 0.0))
    v_nose = np.trapezoid(np.pi * (RC ** 2 - r_nose ** 2), y)
    h_volume = t + RNOSE + (vol - np.pi * RC ** 2 * t - v_nose) / (np.pi * (RC ** 2 - RP ** 2))
    x, yy, z = frame["x"], frame["y"], frame["z"]
    wall = np.hypot(x, yy) > RP
    sector = ((np.arctan2(yy, x)[wall] + np.pi) / (2 * np.pi) * 36).astype(int) % 36
    tops = [z[wall][sector == k].max() for k in range(36) if np.any(sector == k)]
    h_top = float(np.median(tops)) + 0.5 * l0
    return dict(bottom_thickness_mm=round(t, 3), cup_height_mm=round(h_top, 3),
                cup_height_from_volume_mm=round(float(h_volume), 3),
                cup_height_error=round(h_top / float(h_volume) - 1.0, 4))


def part_volume(l0):
    """The cup: the container to its rim less the punch at the end of the stroke (the
    bottom HB - STROKE thick), with the material the punch's nose fillet leaves (Pappus:
    area (1 - pi/4) r^2 at radius RP - r (10 - 3 pi)/(12 - 3 pi))."""
    bottom = HB - STROKE
    fillet = 2 * np.pi * (RP - RNOSE * (10 - 3 * np.pi) / (12 - 3 * np.pi)) * (1 - np.pi / 4) * RNOSE ** 2
    return np.pi * (RC ** 2 * HC - RP ** 2 * (HC - bottom)) + fillet


def cavity_faces(die, centroids):
    """Faces of a die's map that belong to the cavity (for the fill fraction)."""
    return np.ones(len(centroids), bool)


def die_loads(out, frame, l0, stroke_done, copies=1):
    """Where the dies press on the part at the end. The wall's radial pressure -sigma_rr
    (GPa, mean over the wall's particles, r > RP, in the last frame) in 4 mm bands of
    height above the punch face: the first band is the working zone beside the punch's
    nose and land; a free extruded wall carries almost none above it. The normal force
    (kN) on the punch's land and on its relieved shank, from the last die map (mean over
    its interval): the shank stays untouched when the wall is free. A model cut on
    symmetry planes touches the punch over its part only: copies (its number of copies in
    the whole part) scales the map's forces to the whole punch."""
    face = vars_for(l0)["HB"] + 2 * GAP - stroke_done
    x, y, z = frame["x"], frame["y"], frame["z"]
    r = np.hypot(x, y)
    c, s = x / np.maximum(r, 1e-12), y / np.maximum(r, 1e-12)
    srr = frame["sxx"] * c * c + frame["syy"] * s * s + 2.0 * frame["sxy"] * c * s
    bands = {}
    for lo in range(0, 20, 4):
        sel = (r > RP) & (z >= face + lo) & (z < face + lo + 4)
        if sel.sum() >= 10:
            bands[f"{lo}-{lo + 4}"] = round(float(-srr[sel].mean()), 4)
    pts, tris, cells = fg.read_vtp(fg.last_vtp(out, "punch"))
    t = pts[tris]
    cen = t.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    h = cen[:, 2] - pts[:, 2].min()    # height above the punch face
    force = copies * cells["Pressure"] * area
    land = (h > RNOSE + 1e-3) & (h < RNOSE + LAND - 1e-3)
    shank = h > RNOSE + LAND + RELIEF + 1e-3
    return dict(wall_radial_pressure_GPa_by_height_above_punch_face_mm=bands,
                punch_land_force_kN=round(float(force[land].sum()), 2),
                punch_shank_force_kN=round(float(force[shank].sum()), 2))


def force_estimate_kN():
    """Punch force of backward extrusion from the empirical estimate for carbon steel used
    in forming handbooks, p = sigma_y (1.15 + 3.45 ln(A0 / (A0 - A_punch))), on the punch's
    area: 3.47 sigma_y, 267 kN for this container and punch (doc/accuracy-cost.md has it
    beside an upper bound)."""
    a0, ap = np.pi * RC ** 2, np.pi * RP ** 2
    return MATERIAL["sigma_y"] * (1.15 + 3.45 * np.log(a0 / (a0 - ap))) * ap


def force_fe_kN():
    """Steady punch force from the axisymmetric rigid-plastic finite-element solution of
    this backward extrusion (bench/extrusion_reference.py: Coulomb friction 0.1, the land,
    a sharp punch corner, 10 mm of material under the punch; 248.6 kN)."""
    ref = json.loads((Path(__file__).resolve().parents[3] / "bench" /
                      "extrusion_reference.json").read_text())
    return next(r["F_punch_kN"] for r in ref["final_table"] if r["friction"] == "mu=0.1" and r["L"] == 10)


def against_theory(d, l0):
    """The punch force's median over each tenth of the stroke over the empirical estimate
    and over the finite-element solution; the second half is where backward extrusion
    holds its plateau."""
    s = d["stroke_mm"] / vars_for(l0)["stroke"]
    est, fe = force_estimate_kN(), force_fe_kN()
    tenths = [float(np.median(np.abs(d["force_kN"][(s >= k / 10) & (s < (k + 1) / 10 + 1e-9)])))
              for k in range(10)]
    return dict(estimate_kN=round(float(est), 1), finite_element_kN=round(float(fe), 1),
                force_by_tenth_kN=[round(f, 1) for f in tenths],
                second_half_over_estimate=[round(f / est, 4) for f in tenths[5:]],
                second_half_over_finite_element=[round(f / fe, 4) for f in tenths[5:]])

