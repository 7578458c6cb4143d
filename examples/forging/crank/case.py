"""Crankshaft throw, preform die: paper section 2.2.4, Figs. 5, 6, 19-24.

One crank throw forged flat: x along the main axis, y the throw (offset) direction, z the
press axis, parting plane z = 0. Part, mm:
  two main journal stubs  x +-(8 .. 24), diameter 14 on the axis
  two webs (cheeks)       x +-(4 .. 10), 6 thick, from y = -11 (counterweight) to
                          y = +14 (pin end), 16 thick at the counterweight tapering to 13
  crank pin               x -4 .. 4, diameter 10 at y = +8 (the throw)
Depth varies from 0 to 16 mm: the hollow between the webs below the pin is deep in the
finish die; the preform die used here (Fig. 6d) fills it with a 6 mm web blended into the
webs and the pin with a 4 mm smoothing radius. Walls have a 14 degree draft, features
1.5 mm fillets, the flash lands are 2 mm apart when the dies are closed.
Billet: a cylinder of diameter 14.7 and length 47 (7980 mm^3; the preform part holds
7790 mm^3, the finish part 7030 mm^3) along x, on the journal axis (y = 0), resting on the
lower die (on the edges of the journal cavities). (Shifted 1 mm toward the pin, the quick
run gave the same early KE/IE, die fill 0.228 instead of 0.233, peak force 434 kN instead
of 342 kN.) The lower die is fixed; the upper die comes down from first contact until the lands are 2 mm
apart. No reference resets (paper Table 4: up NA).

Start position (`placement`): computed from the lattice particles, not from the continuous
billet: the particle billet is moved down by DZ until its lowest contact sphere just touches
the lower die (zero overlap), and the upper die starts CLEAR = 0.02 mm above its first
contact, so the billet neither floats nor rides with the die. (The lattice billet's outer
particle layer lies up to a particle spacing inside the nominal cylinder; placed from the
cylinder, the quick billet floated 1.1 mm above the lower die and was hit by the upper die
at full speed: KE 16.7 J against an internal energy of 7 J, the press force back to 0.6 kN,
KE/IE up to 16.5.)

Quasi-static acceleration (press_motion.lmp, two stages; no mass scaling): 2 m/s after a
0.2 mm uniform acceleration, held to 1 mm of travel, then a second uniform acceleration to
12 m/s over the next 3.5 mm, 12 m/s to the closed dies. KE/IE is measured as in
doc/forging.md (max over the force-stroke rows from 5 % of the stroke after first contact;
summary.json `ke_ie_max_after_contact`). Why: resting on the edges of the journal grooves,
the billet first gives way under the upper die and travels with it into the lower cavity
(0.3-0.9 mm), with little plastic work, until the lower die stops it; then (1-3.5 mm) it
is bent into the cavity and part of it is carried along at the die speed. Its kinetic
energy goes with the die speed squared in both phases, so each needs a slow die
(measured at l0 1: KE/IE max after contact over the travel each trial covered):
  press motion                                 travel    KE/IE max
  20 m/s after 2 mm (the earlier choice)       10.7 mm   25 % at 1.3 mm (carried at 16 m/s)
  6 m/s after 0.5 mm                            5.5 mm   26 % at 0.6 mm (the give-way)
  6 m/s after 4.5 mm (2.2 m/s at 0.6 mm)        3.0 mm   7.3 % at 0.74 mm
  10 m/s after 3 mm                             6.0 mm   27 % at 0.9 mm
  2 m/s to 1.2 mm, then to 20 m/s over 2.8 mm   2.3 mm   7 % at 2.3 mm, rising (carried at 11 m/s)
  2 m/s to 1.2 mm, then to 15 m/s over 2.3 mm   2.1 mm   3.6 % at 2.1 mm, rising
  this one                                     10.7 mm   3.9 % at 0.85 mm, below 1.6 % from 1 mm
The price is time: 32780 steps instead of 12920 (about 250 s instead of 120 s of LAMMPS
time on 2 ranks).
"""
import functools
import math

import numpy as np

import forging as fg

NAME = "crank"
# With surface loads the crank completes (cut_factor 3.5) but particles sliding over the
# rough facets of its dies exceed the stability bound (105 m/s against 60;
# doc/credibility.md): it runs with the paper's settings and the viscosity switch, which
# keep it within the bound and its dissipation below 5 % of the press work
DEFAULT_METHOD = "switch"
TITLE = "Crankshaft throw (preform die)"
MATERIAL = fg.STEEL_20C
PARAMS = fg.TABLE4["crank"]
RES = {"quick": 1.0, "paper": PARAMS["l0"], "test": 1.2}

FLASH_GAP = 2.0
RBIL, LBIL, YBIL = 7.35, 47.0, 0.0     # billet radius, length, y offset
SLOPE, FILLET = 4.0, 1.5
WEB_H, WEB_BLEND = 3.0, 4.0
LAND = (34.0, 26.0)
SPEED = 12.0                        # press speed (m/s), from S1 + RAMP2 mm on
V1, RAMP = 2.0, 0.2                 # slow stage: uniform acceleration to V1 over the first RAMP mm
S1, RAMP2 = 1.0, 3.5                # then from V1 (at S1 mm) to SPEED over RAMP2 mm
CLEAR = 0.02                        # upper die above its first contact at the start (mm)
DIES = {"lower": "fixed", "upper": "press"}
FILL_DIES = ["lower", "upper"]
PRESS = "upper"
SECTION = dict(normal=(1, 0, 0), distance=7.5)    # through a web (Figs. 20, 22, 23)
VIEW = dict(dir=(1, 0, 0), up=(0, 0, 1))


def _feature(d, half):
    return fg.smin(half, SLOPE * d, FILLET)


def _round_bar(y, yc, r):
    """Half-thickness of a round bar along x (a cylinder seen from above)."""
    return math.sqrt(max(r * r - (y - yc) ** 2, 0.0)) if abs(y - yc) < r else -(abs(y - yc) - r)


def half_thickness(x, y, preform=True):
    ax = abs(x)
    t = -1e9
    if ax > 8.0:        # journals (round, no draft needed: the parting plane is on the axis)
        t = fg.smin(_round_bar(y, 0.0, 7.0), 24.0 - ax, 0.5)
    web_half = 8.0 - 1.5 * min(max((y + 11.0) / 25.0, 0.0), 1.0)
    for s in (-1.0, 1.0):
        t = fg.smax(t, _feature(fg.box(x, y, 7.0 * s, 1.5, 3.0, 12.5, r=3.0), web_half), FILLET)
    if ax < 6.0:        # crank pin
        t = fg.smax(t, _round_bar(y, 8.0, 5.0), FILLET)
    if preform:
        t = fg.smax(t, _feature(fg.box(x, y, 0.0, -3.0, 5.0, 8.0, r=2.0), WEB_H), WEB_BLEND)
    return t


PART_BOUNDS = [-26, -16, -10, 26, 18, 10]    # x0 y0 z0 x1 y1 z1 of the part (mm)


def part_solid(edge=0.5, preform=True):
    return fg.plate_part(lambda x, y: half_thickness(x, y, preform), PART_BOUNDS, edge)


def _placement(l0):
    """Billet axis height resting on the lower die, and the upper die's travel from first
    contact to closed lands, from the half-thickness field (both dies are -t-g/2, t+g/2):
    the continuous estimate that fixes which lattice sites the billet region takes."""
    g = FLASH_GAP
    xs = np.linspace(-0.5 * LBIL, 0.5 * LBIL, 109)
    ys = np.linspace(-RBIL, RBIL, 65)
    lo = hi = -1e9
    for x in xs:
        for yy in ys:
            t = max(half_thickness(x, yy + YBIL), 0.0)
            h = math.sqrt(max(RBIL ** 2 - yy ** 2, 0.0))
            lo = max(lo, -t - 0.5 * g + h)          # axis height so the billet clears the die
            hi = max(hi, h - t - 0.5 * g)           # upper die offset at first contact
    return lo + 0.05 + 0.5 * l0, hi


def billet_particles(l0, zc):
    """The particle centres LAMMPS creates: `lattice sc l0 origin 0.5 0.5 0.5`, region
    cylinder x YB zc RB -LB/2 LB/2 (boundary sites included: the conservative side)."""
    rb, lb = RBIL - 0.5 * l0, int(round(LBIL / l0)) * l0
    ax = lambda lo, hi: (np.arange(math.floor(lo / l0) - 1, math.ceil(hi / l0) + 2) + 0.5) * l0
    X, Y, Z = np.meshgrid(ax(-lb / 2, lb / 2), ax(YBIL - rb, YBIL + rb), ax(zc - rb, zc + rb),
                          indexing="ij")
    p = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    keep = (np.hypot(p[:, 1] - YBIL, p[:, 2] - zc) <= rb + 1e-9) & (np.abs(p[:, 0]) <= lb / 2 + 1e-9)
    return p[keep]


def _closest_on_triangles(p, a, b, c):
    """Closest points on triangles (a, b, c) to points p, all (n, 3) (Ericson 5.1.5)."""
    dot = lambda u, v: np.einsum("ij,ij->i", u, v)
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = dot(ab, ap), dot(ac, ap)
    bp = p - b
    d3, d4 = dot(ab, bp), dot(ac, bp)
    cp = p - c
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        den = va + vb + vc
        q = a + ab * (vb / den)[:, None] + ac * (vc / den)[:, None]
        regions = [  # last wins, so list them in the reverse of Ericson's order
            ((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0),
             b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))[:, None]),
            ((vb <= 0) & (d2 >= 0) & (d6 <= 0), a + ac * (d2 / (d2 - d6))[:, None]),
            ((d6 >= 0) & (d5 <= d6), c),
            ((vc <= 0) & (d1 >= 0) & (d3 <= 0), a + ab * (d1 / (d1 - d3))[:, None]),
            ((d3 >= 0) & (d4 <= d3), b),
            ((d1 <= 0) & (d2 <= 0), a),
        ]
    for m, r in regions:
        q = np.where(m[:, None], r, q)
    return q


def _pairs(pts, mesh, reach):
    """(particle, face) pairs whose plan-view boxes are within reach of each other."""
    tri = np.asarray(mesh.triangles)
    lo, hi = tri[:, :, :2].min(axis=1) - reach, tri[:, :, :2].max(axis=1) + reach
    cell = 2.0
    key = lambda ij: ij[..., 0] * 100003 + ij[..., 1]
    from collections import defaultdict
    bins = defaultdict(list)
    ilo, ihi = np.floor(lo / cell).astype(int), np.floor(hi / cell).astype(int)
    for f in range(len(tri)):
        for i in range(ilo[f, 0], ihi[f, 0] + 1):
            for j in range(ilo[f, 1], ihi[f, 1] + 1):
                bins[(i, j)].append(f)
    pi, fi = [], []
    cells = np.floor(pts[:, :2] / cell).astype(int)
    for k, (i, j) in enumerate(cells):
        fs = np.array(bins.get((i, j), []), int)
        if len(fs):
            fs = fs[np.all((pts[k, :2] >= lo[fs]) & (pts[k, :2] <= hi[fs]), axis=1)]
            pi.append(np.full(len(fs), k)); fi.append(fs)
    return np.concatenate(pi), tri[np.concatenate(fi)]


def _min_gap(pts, pairs, dz, R):
    """Smallest particle-to-die distance minus the contact distance R, billet shifted by dz."""
    pi, t = pairs
    p = pts[pi] + np.array([0.0, 0.0, dz])
    q = _closest_on_triangles(p, t[:, 0], t[:, 1], t[:, 2])
    return float(np.min(np.linalg.norm(p - q, axis=1))) - R


def _bisect(f, lo, hi, tol=1e-4):
    """Root of an increasing f between lo (f < 0) and hi (f > 0)."""
    assert f(lo) < 0 < f(hi), (f(lo), f(hi))
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    return hi


@functools.lru_cache(maxsize=None)
def placement(l0):
    """Start position from the particles themselves (not the continuous billet): the lattice
    billet is moved down by DZ until its lowest contact sphere (radius H_p l0/2) just touches
    the lower die (zero overlap, zero force), and the upper die is placed CLEAR above its
    first contact with the moved billet; its travel from there to closed lands is the stroke.
    Returns (ZB, DZ, stroke, dies)."""
    zc, _ = _placement(l0)
    R = PARAMS["Hp"] * 0.5 * l0
    dies = fg.plate_dies(part_solid(), LAND, 12.0, {"lower": -0.5 * FLASH_GAP,
                                                    "upper": 0.5 * FLASH_GAP})
    pts = billet_particles(l0, zc)
    r = np.hypot(pts[:, 1] - YBIL, pts[:, 2] - zc)
    surf = pts[(r > RBIL - 2.0 * l0) | (np.abs(pts[:, 0]) > 0.5 * LBIL - 2.0 * l0)]
    lower = _pairs(surf, dies["lower"], R + 1.0)
    dz = _bisect(lambda s: _min_gap(surf, lower, s, R), -3.0, 1.0)
    moved = surf + np.array([0.0, 0.0, dz])
    upper = _pairs(moved, dies["upper"], R + 1.0)
    # the upper die raised by `travel`: distance grows with travel (billet shift -travel)
    travel = _bisect(lambda s: _min_gap(moved, upper, -s, R) - CLEAR, 0.0, 20.0)
    dies["upper"].apply_translation((0, 0, travel))
    return round(zc, 4), round(dz, 4), round(travel, 4), dies


def vars_for(l0):
    zc, dz, travel, _ = placement(l0)
    return dict(l0=l0, RB=RBIL - 0.5 * l0, LB=int(round(LBIL / l0)) * l0, YB=YBIL,
                ZB=zc, DZ=dz, stroke=travel, vmax=SPEED, ramp=RAMP, v1=V1, s1=S1, ramp2=RAMP2)


def make_dies(outdir, l0):
    return fg.save_dies(placement(l0)[3], outdir)


def flash_fraction(pos, l0):
    return fg.plate_flash_fraction(half_thickness, pos, l0)


def part_volume(l0):
    return part_solid().volume()


def impression(l0):
    """The closed impression (part plus flash gap over its plan), for the volumetric fill."""
    return fg.plate_cavity(half_thickness, PART_BOUNDS, FLASH_GAP)


def cavity_faces(die, centroids):
    return fg.plate_cavity_faces(half_thickness, centroids)
