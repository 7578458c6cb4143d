"""Sliding (slip) yoke, forged normal to its thickness: paper section 2.2.1, Figs. 1, 2, 7-11.

The part, seen from above (x along its length, y across, z the press axis and its
thickness), mm:
  hub (shank)    x -24 .. -6,  width 13, thickness 10, rounded end
  crossbar       x  -6 ..  2,  width 28, thickness 10
  two legs       x   2 .. 24,  5 wide at |y| 9 .. 14, thickness 8
  two eyes       radius 5.5 at (18, +-11.5), thickness 10 (the cross-pin bosses)
The finish die's central raised region fills the space between the legs (|y| < 9); the
preform die used here (Fig. 2b) replaces it by a smoothed hollow: a 3 mm web, blended into
the legs and the crossbar with a 4 mm smoothing radius, so that the billet does not tear
away from the cavity toward the flash. All walls have a 14 degree draft and 1.5 mm fillets.
Upper and lower dies are symmetric about the parting plane; the flash lands are 2 mm apart
when the dies are closed.

Billet: rectangular block 36 x 24 x 8 mm (6912 mm^3, as many particles carry at l0 0.8;
the preform part holds 6790 mm^3, the finish part 5660 mm^3), lengthwise along the part
and centred on it, resting on the lower die's lands; the lower die is fixed, the upper die
comes down until the lands are 2 mm apart (stroke 6.1 mm). Nearly as wide as the legs (28
mm) and 6 mm shorter than the part at each end, so that it can spread sideways into the
legs and eyes and has room lengthwise inside the cavity. Billets tried at quick resolution
(die fill, flash fraction): 44 x 18 x 9 at 20 m/s (0.37, 0.09; the material escaped
lengthwise into the flash before the legs filled), 44 x 24 x 6.4 at 15 m/s (0.27, 0.14),
this one (0.30, 0.13): the wider billets did not fill better at l0 0.8 (doc/forging.md).

Quasi-static acceleration: press speed 20 m/s, reached by a uniform acceleration over the
first 2 mm (RAMP), so that the die is still slow while the billet, bridging the lower
cavity, is bent into it; no mass scaling. KE/IE is measured as in doc/forging.md: the
maximum of kinetic over internal (elastic + plastic) energy over the force-stroke rows
from 5 % of the stroke after the press first touches the billet to the end (summary.json
`ke_ie_max_after_contact`). Quick run: at most 4.9 % (at 0.36 mm), and 5.9 % at a reset
blow-up at 2.25 mm (doc/forging.md).

The cavity surfaces and the lands are one surface per die (level set of the part's
half-thickness field, cut out of a die block with manifold3d).
"""
import numpy as np

import forging as fg

NAME = "yoke"
TITLE = "Sliding yoke (preform die)"
MATERIAL = fg.STEEL_20C
PARAMS = fg.TABLE4["yoke"]
RES = {"quick": 0.8, "paper": PARAMS["l0"], "test": 1.0}

FLASH_GAP = 2.0                 # land separation with the dies closed
BILLET = (36.0, 24.0, 8.0)      # length, width, thickness
SLOPE = 4.0                     # wall steepness dt/dn (14 degree draft)
FILLET = 1.5                    # blend radius between features
WEB_H, WEB_BLEND = 1.5, 4.0     # preform web half-thickness and smoothing radius
LAND = (34.0, 24.0)             # half extent of the die blocks
SPEED = 20.0                    # press speed (m/s)
RAMP = 2.0                      # uniform acceleration to SPEED over the first RAMP mm
DIES = {"lower": "fixed", "upper": "press"}
FILL_DIES = ["lower", "upper"]
PRESS = "upper"
SECTION = dict(normal=(1, 0, 0), distance=12.0)   # across the legs (Figs. 7, 8)
VIEW = dict(dir=(1, 0, 0), up=(0, 0, 1))


def _feature(d, half):
    """Half-thickness of one feature: drafted wall from the outline, rounded top."""
    return fg.smin(half, SLOPE * d, FILLET)


def half_thickness(x, y, preform=True):
    """Half-thickness t(x, y) of the part (negative outside its outline)."""
    t = _feature(fg.box(x, y, -13.0, 0.0, 11.0, 6.5, r=6.0), 5.0)          # hub
    t = fg.smax(t, _feature(fg.box(x, y, -2.0, 0.0, 4.0, 14.0, r=2.0), 5.0), FILLET)   # crossbar
    for s in (-1.0, 1.0):
        t = fg.smax(t, _feature(fg.box(x, y, 13.0, 11.5 * s, 11.0, 2.5, r=2.0), 4.0), FILLET)
        t = fg.smax(t, _feature(fg.circle(x, y, 18.0, 11.5 * s, 5.5), 5.0), FILLET)
    if preform:
        t = fg.smax(t, _feature(fg.box(x, y, 13.0, 0.0, 11.0, 10.0, r=2.0), WEB_H), WEB_BLEND)
    return t


PART_BOUNDS = [-27, -17, -6, 27, 17, 6]    # x0 y0 z0 x1 y1 z1 of the part (mm)


def part_solid(edge=0.5, preform=True):
    return fg.plate_part(lambda x, y: half_thickness(x, y, preform), PART_BOUNDS, edge)


def vars_for(l0):
    nx, ny, nz = (int(round(b / l0)) for b in BILLET)
    return dict(l0=l0, LX=nx * l0, LY=ny * l0, HZ=nz * l0, gap=FLASH_GAP,
                stroke=nz * l0 - FLASH_GAP + 0.1, vmax=SPEED, ramp=RAMP)


def make_dies(outdir, l0):
    v = vars_for(l0)
    dies = fg.plate_dies(part_solid(), LAND, 8.0, {"lower": -0.5 * FLASH_GAP,
                                                   "upper": v["HZ"] - 0.5 * FLASH_GAP + 0.1})
    return fg.save_dies(dies, outdir)


def flash_fraction(pos, l0):
    return fg.plate_flash_fraction(half_thickness, pos, l0)


def part_volume(l0):
    return part_solid().volume()


def impression(l0):
    """The closed impression (part plus flash gap over its plan), for the volumetric fill."""
    return fg.plate_cavity(half_thickness, PART_BOUNDS, FLASH_GAP)


def cavity_faces(die, centroids):
    return fg.plate_cavity_faces(half_thickness, centroids)
