"""Four-arm offset joint, hot steel at 1000 C: paper section 2.2.3, Figs. 4, 16-18.

Closed upper and lower dies (parting plane z = 0) hold a cross-shaped cavity, mm:
  punch channel along x, diameter 12 (the billet's diameter), through both die ends
  central hub, a sphere of diameter 16 at the origin
  two lateral arms along +y and -y, offset from each other by 6 mm along x (at x = +3 and
  x = -3): an 8 mm neck at the hub widening to 11 mm over 6 mm, then straight to 20 mm
  from the axis, with a hemispherical end
Billet: a cylinder of diameter 12 (minus 0.1 clearance) and length 50 along x, centred
(5650 mm^3; the cavity between the punches at the end of their stroke holds 5510 mm^3).
The dies start closed on it (the billet fits the channel, so closing them does not deform
it); then two cylindrical punches (diameter 11.8) move toward each other along x,
11.5 mm each. The billet is upset along its axis, buckles in the hub and flows through the necks
into the orthogonal arms. Paper Table 2: E 9 GPa, sigma_y 0.023 GPa at 1000 C.

Quasi-static acceleration: each punch 6 m/s (12 m/s closing), reached by a uniform
acceleration over the first 4 mm of its travel (RAMP); no mass scaling. Hot steel stores
little energy: the billet upsets at about 2.5 kN per punch, so the internal energy grows
by only ~5 J per mm of stroke while both billet halves slide toward the hub at the punch
speed. At constant acceleration a both grow linearly with the travel, KE/IE ~ M a / (2 F),
so the ramp keeps the ratio flat at about 1-2 % (quick run: at most 2.3 %) instead of the
30 % that 8 m/s from a 0.5 mm ramp gave, except for a spike of 27 % at 4.8 mm that is not
the punches' doing: right after the second reference reset some particles in the hub reach
234 m/s (also on 1 MPI rank; doc/forging.md, reset blow-ups). KE/IE is measured as in
doc/forging.md: the maximum of kinetic over internal (elastic + plastic) energy over the
force-stroke rows from 5 % of the stroke after the press first touches the billet to the
end (summary.json `ke_ie_max_after_contact`).
"""
import numpy as np

import forging as fg

NAME = "fourarm"
TITLE = "Four-arm offset joint (1000 C)"
MATERIAL = fg.STEEL_1000C
PARAMS = fg.TABLE4["fourarm"]
RES = {"quick": 0.8, "paper": PARAMS["l0"], "test": 1.0}

RB, LB = 6.0, 50.0            # channel radius, billet length
RH = 8.0                      # hub radius
OFFSET = 3.0                  # lateral arm offset along x (each side)
RNECK, RARM, LARM = 4.0, 5.5, 20.0
HALF = 40.0                   # die block half length (channel exits at x = +-HALF)
STROKE = 11.5                 # travel of each punch
SPEED = 6.0                   # each punch (m/s); closing speed 12 m/s
RAMP = 4.0                    # uniform acceleration to SPEED over the first RAMP mm
DIES = {"upper": "fixed", "lower": "fixed", "left": "press", "right": "press"}
FILL_DIES = ["upper", "lower"]
PRESS = "left"
PLOT = {"left punch": "force_kN", "right punch": "right_force_kN"}
SECTION = dict(normal=(0, 0, 1), distance=0.0)    # the parting plane (Fig. 16)
VIEW = dict(dir=(0, 0, 1), up=(0, 1, 0))


def cavity(segments=64):
    M = fg.mf.Manifold
    chan = M.cylinder(2 * HALF, RB, circular_segments=segments).translate((0, 0, -HALF)).rotate((0, 90, 0))
    hub = M.sphere(RH, circular_segments=segments)
    cav = chan + hub
    for s in (1.0, -1.0):
        inner = M.cylinder(RH, RNECK, circular_segments=segments)                  # hub to neck
        neck = M.cylinder(6.0, RNECK, RARM, circular_segments=segments).translate((0, 0, RH - 1.0))
        zend = LARM - RARM
        arm = M.cylinder(zend - RH - 4.9, RARM, circular_segments=segments).translate((0, 0, RH + 4.9))
        end = M.sphere(RARM, circular_segments=segments).translate((0, 0, zend))
        a = (inner + neck + arm + end).rotate((-90 * s, 0, 0)).translate((OFFSET * s, 0, 0))
        cav = cav + a
    return cav


def vars_for(l0):
    n = int(round(LB / l0))
    return dict(l0=l0, RB=RB - 0.5 * l0 - 0.05, LB=n * l0, stroke=STROKE, vmax=SPEED, ramp=RAMP)


def make_dies(outdir, l0):
    M = fg.mf.Manifold
    cav = cavity()
    hx, hy, hz = HALF, LARM + 8.0, RH + 6.0
    dies = {}
    for name, z0 in (("upper", 0.0), ("lower", -hz)):
        block = M.cube((2 * hx, 2 * hy, hz)).translate((-hx, -hy, z0))
        outer = z0 + hz if name == "upper" else z0
        surf = fg.working_surface(
            block - cav, lambda c, n, outer=outer: (np.abs(c[:, 2] - outer) > 1e-6)
            & (np.abs(c[:, 0]) < hx - 1e-6) & (np.abs(c[:, 1]) < hy - 1e-6)
            & (np.abs(c[:, 2]) > 1e-6))            # not the parting-plane faces
        fg.save_stl(surf, outdir / f"{name}.stl")
        dies[name] = surf
    lb = vars_for(l0)["LB"]
    for name, s in (("left", -1.0), ("right", 1.0)):
        p = M.cylinder(30.0, RB - 0.1, circular_segments=64).rotate((0, 90, 0))  # along +x from 0
        p = p.translate((0.5 * lb + 0.1, 0, 0)) if s > 0 else p.rotate((0, 0, 180)).translate((-0.5 * lb - 0.1, 0, 0))
        tm = fg.to_trimesh(p)
        fg.save_stl(tm, outdir / f"{name}.stl")
        dies[name] = tm
    return dies


def flash_fraction(pos, l0):
    """Particles that left the closed cavity (leaked past a punch or through the dies)."""
    return 1.0 - float(fg.inside(fg.to_trimesh(cavity(32)), pos).mean())


def impression_solid(l0):
    """The closed cavity at the end of the stroke: the dies' cavity between the punch faces
    (each has moved STROKE in from 0.1 mm off the billet's end)."""
    xp = 0.5 * vars_for(l0)["LB"] + 0.1 - STROKE
    box = fg.mf.Manifold.cube((2 * xp, 2 * (LARM + 1.0), 2 * (RH + 1.0))).translate(
        (-xp, -(LARM + 1.0), -(RH + 1.0)))
    return cavity() ^ box


def part_volume(l0):
    """The joint is the closed cavity it is forged in."""
    return impression_solid(l0).volume()


def impression(l0):
    """The closed cavity for the volumetric fill."""
    return fg.solid_cavity(impression_solid(l0))


def cavity_faces(die, centroids):
    """The cavity faces the material must fill: all but the channel behind the punches."""
    return np.abs(centroids[:, 0]) < 0.5 * LB - STROKE + 0.5
