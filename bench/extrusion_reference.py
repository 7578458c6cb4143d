"""Independent rigid-plastic FE reference: steady axisymmetric backward extrusion.

Problem
-------
Punch radius a = 7 mm, container radius b = 10 mm, land of length 2 mm on the punch above
its face (above the land the punch is relieved). Rigid-perfectly-plastic von Mises,
flow stress sigma = 0.5 GPa. The punch's 1 mm nose radius is ignored (sharp corner).

Method (Kobayashi-Oh-Altan rigid-plastic flow formulation, steady, Eulerian)
---------------------------------------------------------------------------
Solved in the punch's frame: the punch is at rest, the container and the billet's bottom
move up at U = 1. One fixed mesh (no updating): the billet below the punch face,
0 <= r <= b, -L <= z <= 0, plus the annulus a <= r <= b, 0 <= z <= H_out. The element
routines (4-node quads, 2x2 Gauss deviatoric term sigma*sqrt(edot_bar^2 + e0^2), 1-point
penalty incompressibility, Kp = kpfac * sigma / edot_mean, Newton with Armijo line
search, block-tridiagonal solve) are imported from bench/upset_reference.py. The
structured grid covers the whole rectangle 0 <= r <= b, -L <= z <= H_out (nodes at
r = a, z = 0 and z = 2 exactly); elements in r < a, z > 0 are left out and the nodes there
(touched by no element) are fixed dummies, so the block-tridiagonal solver applies as is.
edot_mean = U/(b - a); e0 = e0fac * edot_mean.

Mesh: tensor-product grid graded towards the punch corner (a, 0): element size
min(h, hc + 0.25 d), d the distance from r = a (in r) and from z = 0 (in z); default
hc = h/32 (--uniform: plain uniform grid of size h).

Boundary conditions (punch frame)
* bottom z = -L: w = U, u = 0 (sticking to the container bottom);
* axis r = 0: u = 0;
* container wall r = b (all z > -L): u = 0, Coulomb friction on the slip w - U;
* punch face z = 0, 0 <= r < a: w = 0, Coulomb friction on the radial slip u;
* punch corner node (a, 0): u = w = 0 (default, --corner stick: the node touches face and
  land); --corner land: u = 0 only (w free, friction), --corner face: w = 0 only. Stick
  converges from above (O(hc)); the land variant converges much faster and lies ~0.4 %
  lower at the finest mesh, but lets a little mass cross the boundary next to the corner
  (0.1-0.2 % at hc = h/32);
* land r = a, 0 < z <= 2: u = 0, Coulomb friction on the slip w;
* r = a, z > 2: traction free; outflow z = H_out: traction free (default) or w = V =
  U b^2/(b^2 - a^2) (--outflow fixed).
Coulomb friction: nodal force -mu N (2/pi) atan(slip/u0), N the nodal normal reaction
(positive = compressive) of the previous Newton iteration (friction only where N > 0);
friction-factor variant (--m): -m k A_node (2/pi) atan(slip/u0), k = sigma/sqrt(3),
A_node the lumped 2 pi r area.
Tensile contact: the land just above the sharp corner (z < ~1.5 mm) and the container
wall near the exit carry a tensile normal reaction. On a fixed Eulerian mesh releasing
such a node lets material cross the boundary (the free surface would have to move), so
by default the contact is kept as a kinematic streamline condition u = 0 without friction
and the tensile force is reported (tensile_force_kN). --release frees those nodes instead
and is reported as a variant (mass balance then off by ~0.15 %).

Output: punch-face force F_face (z-reactions of the face nodes, corner included), land
axial friction force F_land, total F_punch = F_face + F_land (kN = GPa mm^2); p = F_face /
(pi a^2), given as p/sigma.

Checks printed per run: mass balance (flux through the outflow and through a section of
the annulus vs U pi b^2), power balance (power of the driven boundaries U*(F_bottom +
F_container) [+ V*F_outflow] vs plastic dissipation + friction dissipation; F_punch*U is
the same number by exact axial equilibrium), a stress-based face force (centroid sigma_z
of the element row under the face).

Validation (details and numbers: /tmp/extrusion_fe_report.md; mu = 0.1, L = 10):
mass balance error ~1e-5; power balance -2.4e-4; mesh h = 0.5/0.35/0.25/0.18 (hc = h/32)
gives p/sigma 3.256/3.243/3.236/3.230; e0 and u0 x10 and /10 change p/sigma by <= 0.003;
Kp x10: < 1e-4; H_out 4/5/6 and L 6/10/15: < 0.001; mu = 0: p/sigma = 3.01, below the
upper bound 3.726 of bench/extrusion_upper_bound.py and above the ideal-work estimate
(b^2/a^2) ln(b^2/(b^2 - a^2)) = 1.374.

Usage: python bench/extrusion_reference.py --mu 0.1 --L 10 --h 0.35 --out FILE.json
"""
import argparse
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from upset_reference import (DMAT, Geometry, assemble_blocks, assemble_vec,  # noqa: E402
                             armijo, block_solve, element_rates, friction_pot,
                             internal)

A, B, LAND, SIGMA, U = 7.0, 10.0, 2.0, 0.5, 1.0
V = U * B ** 2 / (B ** 2 - A ** 2)


def grid_1d(breaks, h, focus=(), hc=None, growth=0.25):
    """Nodes between the break points (all kept as nodes). Element size
    s(x) = min(h, hc + growth * d(x)), d the distance to the nearest focus point (the punch
    corner), so the mesh is graded from hc at the corner to h; hc = None: uniform h."""
    def size(x):
        if hc is None or not len(focus):
            return h
        d = min(abs(x - f) for f in focus)
        return min(h, hc + growth * d)

    pts = [breaks[0]]
    for x0, x1 in zip(breaks[:-1], breaks[1:]):
        # march with the size function, then scale the piece to end exactly at x1
        xs = [x0]
        while xs[-1] < x1 - 1e-12:
            xm = xs[-1]
            s1 = size(xm)
            s2 = size(min(xm + s1, x1))
            xs.append(xm + 0.5 * (s1 + s2))
        n = max(1, len(xs) - 1)
        if xs[-1] - x1 > 0.5 * (xs[-1] - xs[-2]) and n > 1:
            n -= 1
        xs = np.array(xs[:n + 1])
        xs = x0 + (xs - x0) * (x1 - x0) / (xs[-1] - x0)
        pts.extend(xs[1:].tolist())
    return np.array(pts)


def make_mesh(h, L, Hout, a=A, b=B, land=LAND, hc=None, growth=0.25):
    """Rectangular node grid (row by row, r fastest); elements only in the L-shaped domain.
    hc: element size at the punch corner (graded tensor-product mesh), None: uniform."""
    r = grid_1d([0.0, a, b], h, (a,), hc, growth)
    zb = [-L, 0.0, land, Hout] if Hout > land else [-L, 0.0, Hout]
    z = grid_1d(zb, h, (0.0,), hc, growth)
    nr, nz = len(r) - 1, len(z) - 1
    R, Z = np.meshgrid(r, z)
    X = np.column_stack([R.ravel(), Z.ravel()])
    conn = []
    for j in range(nz):
        for i in range(nr):
            rc, zc = 0.5 * (r[i] + r[i + 1]), 0.5 * (z[j] + z[j + 1])
            if zc < 0 or rc > a:
                n0 = j * (nr + 1) + i
                conn.append([n0, n0 + 1, n0 + nr + 2, n0 + nr + 1])
    return X, np.array(conn), r, z


def lumped_area(X, nodes, coord):
    """2 pi r-weighted lumped area of a line of nodes (ordered), coord 0: along r, 1: along z."""
    Ar = np.zeros(len(nodes))
    for k in range(len(nodes) - 1):
        p, q = X[nodes[k]], X[nodes[k + 1]]
        if coord == 0:
            ra, rb = p[0], q[0]
            Ls = abs(rb - ra)
            Ar[k] += 2 * np.pi * Ls * (2 * ra + rb) / 6
            Ar[k + 1] += 2 * np.pi * Ls * (ra + 2 * rb) / 6
        else:
            Ls = abs(q[1] - p[1])
            Ar[k] += np.pi * p[0] * Ls
            Ar[k + 1] += np.pi * q[0] * Ls
    return Ar


class Extrusion:
    def __init__(self, h=0.35, L=10.0, Hout=5.0, mu=0.1, m=None, u0=1e-3, e0fac=1e-3,
                 kpfac=1e6, outflow='free', tol=1e-8, release=False, corner='stick', hc=None):
        self.h, self.L, self.Hout, self.mu, self.mfac = h, L, Hout, mu, m
        self.u0, self.e0fac, self.kpfac, self.outflow, self.tol = u0, e0fac, kpfac, outflow, tol
        self.do_release = release
        self.corner_mode = corner
        self.hc = hc
        self.X, self.conn, self.r, self.z = make_mesh(h, L, Hout, hc=hc)
        nr, nz = len(self.r) - 1, len(self.z) - 1
        self.nr, self.nz = nr, nz
        self.nn = len(self.X)
        self.ndof = 2 * self.nn
        self.m = 2 * (nr + 1)
        self.nrow = nz + 1
        self.ids = np.arange(self.nn).reshape(nz + 1, nr + 1)
        self.ia = int(np.argmin(abs(self.r - A)))
        self.j0 = int(np.argmin(abs(self.z)))
        self.jl = int(np.argmin(abs(self.z - LAND)))
        self.geo = Geometry(self.X, self.conn)
        used = np.zeros(self.nn, bool)
        used[self.conn.ravel()] = True
        self.dummy = ~used
        ids, ia, j0, jl = self.ids, self.ia, self.j0, self.jl
        self.bottom = ids[0, :]
        self.axis = ids[:j0 + 1, 0]
        # container wall above the bottom corner (without the outflow corner if w = V there)
        self.wall = ids[1:nz + 1 if outflow == 'free' else nz, nr]
        self.corner = ids[j0, ia]
        face_line = ids[j0, :ia + 1]                 # axis ... corner
        land_line = ids[j0:jl + 1, ia]               # corner ... end of the land
        face_area = lumped_area(self.X, face_line, 0)
        land_area = lumped_area(self.X, land_line, 1)
        nf = ia + 1 if corner == 'face' else ia
        l0 = 0 if corner == 'land' else 1
        self.face = face_line[:nf]
        self.land = land_line[l0:]
        self.outrow = ids[nz, ia:]
        # friction groups: nodes, slip dof (0 = u, 1 = w), normal dof, sign of the compressive
        # normal reaction, velocity of the die, lumped area
        self.groups = {
            'face': dict(nodes=self.face, sdof=0, ndof=1, nsign=-1.0, vref=0.0, area=face_area[:nf]),
            'land': dict(nodes=self.land, sdof=1, ndof=0, nsign=+1.0, vref=0.0, area=land_area[l0:]),
            'wall': dict(nodes=self.wall, sdof=1, ndof=0, nsign=-1.0, vref=U,
                         area=lumped_area(self.X, ids[:, nr], 1)[1:1 + len(self.wall)]),
        }
        for g in self.groups.values():
            g['active'] = np.ones(len(g['nodes']), bool)
        self.released = 0
        self.emean = U / (B - A)
        self.v = self.initial_guess()

    def initial_guess(self):
        v = np.zeros(self.ndof)
        zz = self.X[:, 1]
        v[1::2] = np.where(zz < 0, U * np.clip(-zz / 2.0, 0, 1), V)
        return v

    def prescribed(self):
        """Fixed mask and prescribed values."""
        fx = np.zeros(self.ndof, bool)
        val = np.zeros(self.ndof)
        d = np.where(self.dummy)[0]
        fx[2 * d] = fx[2 * d + 1] = True
        fx[2 * self.bottom] = True
        fx[2 * self.bottom + 1] = True
        val[2 * self.bottom + 1] = U
        fx[2 * self.axis] = True
        if self.corner_mode == 'stick':
            fx[2 * self.corner] = fx[2 * self.corner + 1] = True
        for name, g in self.groups.items():
            n = g['nodes'][g['active']]
            fx[2 * n + g['ndof']] = True
        if self.outflow == 'fixed':
            fx[2 * self.outrow + 1] = True
            val[2 * self.outrow + 1] = V
        return fx, val

    def friction_dofs(self, N):
        """Concatenated slip DOFs, reference velocities and friction limits mu*N (or m k A)."""
        dofs, vref, lim = [], [], []
        k = SIGMA / np.sqrt(3)
        for name, g in self.groups.items():
            act = g['active']
            n = g['nodes'][act]
            dofs.append(2 * n + g['sdof'])
            vref.append(np.full(len(n), g['vref']))
            if self.mfac is not None:
                lim.append(self.mfac * k * g['area'][act])
            else:
                lim.append(self.mu * np.maximum(N[n], 0.0))
        return np.concatenate(dofs), np.concatenate(vref), np.concatenate(lim)

    def normals(self, g_int):
        """Nodal normal reactions (compressive > 0) of all contact nodes."""
        N = np.zeros(self.nn)
        for g in self.groups.values():
            n = g['nodes']
            N[n] = g['nsign'] * g_int[2 * n + g['ndof']]
        return N

    def solve(self, maxit=300, verbose=False):
        geo = self.geo
        sig = np.full(len(self.conn), SIGMA)
        e0 = self.e0fac * self.emean
        Kp = self.kpfac * SIGMA / self.emean
        fixed, val = self.prescribed()
        v = self.v.copy()
        v[fixed] = val[fixed]
        _, fe, _ = internal(geo, v, sig, e0, Kp, need_hess=False)
        N = self.normals(assemble_vec(geo, fe, self.ndof))
        u0 = self.u0
        for it in range(maxit):
            sd, vr, lim = self.friction_dofs(N)
            E, fe, Ke = internal(geo, v, sig, e0, Kp)
            g = assemble_vec(geo, fe, self.ndof)
            Nnew = self.normals(g)
            s = v[sd] - vr
            g[sd] += lim * (2 / np.pi) * np.arctan(s / u0)
            blk = assemble_blocks(geo, Ke, self.m, self.nrow)
            hf = lim * (2 / np.pi) * u0 / (u0 ** 2 + s ** 2)
            blk[sd // self.m, sd % self.m, sd % self.m] += hf
            gr = g.copy()
            gr[fixed] = 0.0
            dv = block_solve(blk, -gr, fixed, self.m)
            alpha, v = armijo(lambda w: internal(geo, w, sig, e0, Kp, need_hess=False)[0]
                              + friction_pot(w[sd] - vr, lim, u0),
                              v, dv, E + friction_pot(s, lim, u0), gr @ dv, 40)
            dN = np.max(np.abs(Nnew - N)) / max(np.max(np.abs(Nnew)), 1e-30)
            N = Nnew if it < 100 else N + 0.5 * (Nnew - N)
            dvn = alpha * np.max(np.abs(dv)) / np.max(np.abs(v))
            if verbose:
                print(f'   it {it} E={E:.6e} alpha={alpha:.3g} dv={dvn:.2e} dN={dN:.2e}', flush=True)
            if dvn < self.tol and dN < 1e-6 and it > 0:
                break
        self.converged = it < maxit - 1
        self.last_dv, self.last_dN = float(dvn), float(dN)
        self.iters = it + 1
        self.v = v
        _, fe, _ = internal(geo, v, sig, e0, Kp, need_hess=False)
        self.g = assemble_vec(geo, fe, self.ndof)
        self.N = self.normals(self.g)
        return self.iters

    def release(self):
        """Release contact nodes whose normal reaction is tensile."""
        nrel = 0
        for name, g in self.groups.items():
            bad = g['active'] & (self.N[g['nodes']] < 0)
            if np.any(bad):
                g['active'] &= ~bad
                nrel += int(bad.sum())
        self.released += nrel
        return nrel

    def run(self, verbose=False):
        t0 = time.time()
        its = self.solve(verbose=verbose)
        for _ in range(10 if self.do_release else 0):
            if not self.release():
                break
            its += self.solve(verbose=verbose)
        self.wall_s = time.time() - t0
        self.total_iters = its
        return self.results()

    # ---------------------------------------------------------------- diagnostics
    def friction_forces(self):
        """Friction force on the material per group (z or r component) and its dissipation."""
        out = {}
        k = SIGMA / np.sqrt(3)
        for name, g in self.groups.items():
            act = g['active']
            n = g['nodes'][act]
            s = self.v[2 * n + g['sdof']] - g['vref']
            lim = self.mfac * k * g['area'][act] if self.mfac is not None else \
                self.mu * np.maximum(self.N[n], 0.0)
            f = -lim * (2 / np.pi) * np.arctan(s / self.u0)
            out[name] = (f, s, n)
        return out

    def results(self):
        g, v = self.g, self.v
        ff = self.friction_forces()
        pnodes = np.append(self.face, self.corner) if self.corner_mode == 'stick' else self.face
        F_face = -np.sum(g[2 * pnodes + 1])
        F_land = -np.sum(ff['land'][0])
        # driven boundaries (forces on the material, z components)
        F_bot = np.sum(g[2 * self.bottom + 1])
        F_wall = np.sum(ff['wall'][0])
        F_out = np.sum(g[2 * self.outrow + 1]) if self.outflow == 'fixed' else 0.0
        # internal dissipation (plastic + penalty) and friction dissipation
        geo = self.geo
        e, ev = element_rates(geo, v)
        eb = np.sqrt(np.einsum('egi,ij,egj->eg', e, DMAT, e))
        D_int = SIGMA * np.sum(eb * geo.Wg)
        Kp = self.kpfac * SIGMA / self.emean
        D_pen = Kp * np.sum(ev ** 2 * geo.Wc)
        D_fric = sum(float(np.sum(-f * s)) for f, s, _ in ff.values())
        P_drive = U * (F_bot + F_wall) + (V * F_out if self.outflow == 'fixed' else 0.0)
        P_all = float(g @ v)  # all external forces x velocities (identity check)
        # mass balance: flux through the outflow row and through the mid-annulus section
        flux_out = self.flux(self.nz)
        jm = (self.jl + self.nz) // 2
        flux_mid = self.flux(jm)
        Q = U * np.pi * B ** 2
        # stress-based face force from the element row under the face (centroid sigma_z)
        F_stress = self.stress_face_force()
        # wall/land normal reactions, tensile nodes
        tens = {name: int(np.sum(self.N[gr['nodes'][gr['active']]] < 0)) for name, gr in self.groups.items()}
        tens_kN = {name: float(np.sum(np.minimum(self.N[gr['nodes'][gr['active']]], 0)))
                   for name, gr in self.groups.items()}
        fs = self.ids[self.jl + 1:, self.ia]
        u_free_max = float(np.max(np.abs(v[2 * fs]))) if len(fs) else 0.0
        res = dict(h=self.h, hc=self.hc, corner=self.corner_mode, L=self.L, Hout=self.Hout, mu=self.mu, m=self.mfac, u0=self.u0,
                   e0fac=self.e0fac, kpfac=self.kpfac, outflow=self.outflow,
                   n_elem=len(self.conn), n_dof_active=int(np.sum(~self.prescribed()[0])),
                   F_face_kN=F_face, F_land_kN=F_land, F_punch_kN=F_face + F_land,
                   p_over_sigma=F_face / (np.pi * A ** 2) / SIGMA,
                   ptot_over_sigma=(F_face + F_land) / (np.pi * A ** 2) / SIGMA,
                   F_bottom_kN=F_bot, F_wall_kN=F_wall, F_outflow_kN=F_out,
                   F_face_stress_kN=F_stress,
                   power_drive=P_drive, power_punch_lab=(F_face + F_land) * U,
                   D_plastic=D_int, D_penalty=D_pen, D_friction=D_fric,
                   power_balance_rel=P_drive / (D_int + D_fric) - 1,
                   power_identity_rel=P_all / (D_int + D_pen) - 1,
                   flux_out_rel=flux_out / Q - 1, flux_mid_rel=flux_mid / Q - 1,
                   released_nodes=self.released, tensile_nodes=tens, tensile_force_kN=tens_kN,
                   u_free_surface_max=u_free_max,
                   land_normal_kN=float(np.sum(self.N[self.land])),
                   iters=self.total_iters, converged=bool(self.converged),
                   last_dv=self.last_dv, last_dN=self.last_dN, wall_s=self.wall_s)
        return res

    def flux(self, j):
        """int w 2 pi r dr over the annulus at node row j (trapezoid with linear w)."""
        n = self.ids[j, self.ia:]
        rr = self.X[n, 0]
        w = self.v[2 * n + 1]
        q = 0.0
        for k in range(len(n) - 1):
            r1, r2, w1, w2 = rr[k], rr[k + 1], w[k], w[k + 1]
            dr = r2 - r1
            q += 2 * np.pi * dr * (w1 * (2 * r1 + r2) + w2 * (r1 + 2 * r2)) / 6
        return q

    def stress_face_force(self):
        """-int sigma_z dA over r < a, from the centroid stresses of the row under the face."""
        geo = self.geo
        e, ev = element_rates(geo, self.v)
        e0 = self.e0fac * self.emean
        De = np.einsum('ij,egj->egi', DMAT, e)
        ebe = np.sqrt(np.einsum('egi,egi->eg', e, De) + e0 ** 2)
        sz = (SIGMA * De[:, :, 1] / ebe).mean(1) + self.kpfac * SIGMA / self.emean * ev
        Xe = self.X[self.conn]
        zc = Xe[:, :, 1].mean(1)
        rc = Xe[:, :, 0].mean(1)
        zrow = 0.5 * (self.z[self.j0 - 1] + self.z[self.j0])
        sel = (np.abs(zc - zrow) < 1e-9) & (rc < A)
        r1, r2 = Xe[sel, 0, 0], Xe[sel, 1, 0]
        return float(-np.sum(sz[sel] * np.pi * (r2 ** 2 - r1 ** 2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--mu', type=float, default=0.1)
    ap.add_argument('--m', type=float, default=None, help='friction factor (tau = m k) instead of mu')
    ap.add_argument('--L', type=float, default=10.0, help='billet thickness below the punch face')
    ap.add_argument('--Hout', type=float, default=5.0, help='annulus length above the face')
    ap.add_argument('--h', type=float, default=0.35, help='element size (mm)')
    ap.add_argument('--hc', type=float, default=None,
                    help='element size at the punch corner (graded mesh); default h/32')
    ap.add_argument('--uniform', action='store_true', help='uniform mesh (no grading)')
    ap.add_argument('--u0', type=float, default=1e-3)
    ap.add_argument('--e0fac', type=float, default=1e-3)
    ap.add_argument('--kpfac', type=float, default=1e6)
    ap.add_argument('--outflow', choices=['free', 'fixed'], default='free')
    ap.add_argument('--release', action='store_true',
                    help='release tensile contact nodes (lets material cross the fixed boundary)')
    ap.add_argument('--corner', choices=['stick', 'face', 'land'], default='stick',
                    help='punch corner node: u = w = 0, or a face node (w = 0), or a land node (u = 0)')
    ap.add_argument('--verbose', action='store_true')
    ap.add_argument('--out', type=str, default=None)
    a = ap.parse_args()
    mu = 0.0 if a.m is not None else a.mu
    model = Extrusion(a.h, a.L, a.Hout, mu, a.m, a.u0, a.e0fac, a.kpfac, a.outflow,
                      release=a.release, corner=a.corner,
                      hc=None if a.uniform else (a.hc or a.h / 32))
    res = model.run(verbose=a.verbose)
    print(json.dumps({k: (round(v, 6) if isinstance(v, float) else v) for k, v in res.items()}))
    if a.out:
        with open(a.out, 'w') as f:
            json.dump(res, f, indent=1)


if __name__ == '__main__':
    main()
