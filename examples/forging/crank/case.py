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
7790 mm^3, the finish part 7030 mm^3) along x, shifted 1 mm toward the pin, resting on the
lower die (on the edges of the journal cavities). The
lower die is fixed; the upper die comes down from first contact until the lands are 2 mm
apart. No reference resets (paper Table 4: up NA).
"""
import math

import numpy as np

import forging as fg

NAME = "crank"
TITLE = "Crankshaft throw (preform die)"
MATERIAL = fg.STEEL_20C
PARAMS = fg.TABLE4["crank"]
RES = {"quick": 1.0, "paper": PARAMS["l0"], "test": 1.2}

FLASH_GAP = 2.0
RBIL, LBIL, YBIL = 7.35, 47.0, 1.0     # billet radius, length, y offset
SLOPE, FILLET = 4.0, 1.5
WEB_H, WEB_BLEND = 3.0, 4.0
LAND = (34.0, 26.0)
SPEED = 20.0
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


def part_solid(edge=0.5, preform=True):
    return fg.plate_part(lambda x, y: half_thickness(x, y, preform), [-26, -16, -10, 26, 18, 10], edge)


def _placement(l0):
    """Billet axis height resting on the lower die, and the upper die's travel from first
    contact to closed lands, from the half-thickness field (both dies are -t-g/2, t+g/2)."""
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
    # margins: the particles' contact spheres (radius l0/2) meet the steep journal walls
    # before the continuous billet surface does
    zc = lo + 0.05 + 0.5 * l0
    return zc, zc + hi + 0.05 + 0.5 * l0


def vars_for(l0):
    zc, travel = _placement(l0)
    return dict(l0=l0, RB=RBIL - 0.5 * l0, LB=int(round(LBIL / l0)) * l0, YB=YBIL,
                ZB=round(zc, 4), stroke=round(travel, 4), vmax=SPEED)


def make_dies(outdir, l0):
    v = vars_for(l0)
    dies = fg.plate_dies(part_solid(), LAND, 12.0, {"lower": -0.5 * FLASH_GAP,
                                                    "upper": 0.5 * FLASH_GAP + v["stroke"]})
    return fg.save_dies(dies, outdir)


def flash_fraction(pos, l0):
    return fg.plate_flash_fraction(half_thickness, pos, l0)


def cavity_faces(die, centroids):
    return fg.plate_cavity_faces(half_thickness, centroids)
