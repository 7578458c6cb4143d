#!/usr/bin/env python3
"""Upper bound of the steady punch pressure of axisymmetric backward extrusion, for the
quick pipe's geometry (punch radius a 7 mm, container radius b 10 mm, flow stress 0.5 GPa,
a land of 2 mm). An independent estimate of the force doc/accuracy-cost.md compares the
quick pipe with.

Kinematically admissible field, steady in the punch's frame (the punch at rest, the
container and the material far below moving up at U; the extruded wall moves up at
V = U b^2 / (b^2 - a^2)). A deforming layer of height h under the punch face:
  core (r < a): w = -U z / h, u = U r / (2 h) (uniform compression to rest at the face);
  ring (a < r < b): w = U + (V - U)(z + h) / h, u = (V a^2 - (V - U) r^2) / (2 h r)
  (incompressible, u continuous at r = a, u = 0 at the container);
rigid below (z < -h) and in the annulus above the layer. Power = plastic work in the core
and the ring (sigma times the equivalent strain rate), shear k |jump| on the velocity
discontinuities (the cylinder r = a, the planes z = -h and, in the ring, z = 0), and
friction m k |slip| on the punch face, the container beside the layer and the land (both
faces); k = sigma / sqrt(3), m the friction factor. The bound is the minimum over h of
power / (pi a^2 U).

  bench/extrusion_upper_bound.py [--m 0 0.2 0.35 0.5]
"""
import argparse
import math

A, B, SIGMA, LAND = 7.0, 10.0, 0.5, 2.0


def pressure(h, m, a=A, b=B, s=SIGMA, land=LAND, n=4000):
    """The field's punch pressure (GPa) for a layer of height h (mm), friction factor m."""
    k, U = s / math.sqrt(3.0), 1.0
    V = U * b * b / (b * b - a * a)
    c = V - U
    power = s * U * math.pi * a * a                    # core: strain rate U/h over pi a^2 h
    dr = (b - a) / n
    ring = slip = 0.0
    for i in range(n):
        r = a + (i + 0.5) * dr
        q = V * a * a / (r * r)
        ring += 2.0 * math.pi * r * math.sqrt(q * q / 3.0 + c * c) * dr    # h x rate / h
        slip += 2.0 * math.pi * r * abs((V * a * a - c * r * r) / (2.0 * h * r)) * dr
    power += s * ring
    power += k * 2.0 * slip                            # ring at z = 0 and z = -h
    power += k * math.pi * U * a ** 3 / (3.0 * h)      # core at z = -h
    power += k * math.pi * a * h * V                   # the cylinder r = a
    power += m * k * math.pi * U * a ** 3 / (3.0 * h)  # punch face
    power += m * k * math.pi * b * c * h               # container beside the layer
    power += m * k * 2.0 * math.pi * (a * V + b * c) * land    # land and container there
    return power / (math.pi * a * a * U)


def bound(m):
    """(pressure GPa, h mm) minimising over h from 0.2 to 20 mm."""
    return min((pressure(h / 100.0, m), h / 100.0) for h in range(20, 2001, 2))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--m", type=float, nargs="+", default=[0.0, 0.2, 0.35, 0.5])
    args = ap.parse_args()
    print("friction factor m | p/sigma | layer h (mm) | punch force (kN)")
    for m in args.m:
        p, h = bound(m)
        print(f"{m:.2f} | {p / SIGMA:.3f} | {h:.2f} | {p * math.pi * A * A:.1f}")


if __name__ == "__main__":
    main()
