"""Independent rigid-plastic FE reference for cylinder upsetting with Coulomb friction.

Problem
-------
Cylinder R0 = 6 mm, h0 = 6 mm, compressed between flat rigid parallel dies.
Rigid-plastic von Mises, flow stress sigma = 0.5 + 0.002*eps_bar GPa (the hardening
is carried per element), quasi-static, Coulomb friction tau = mu*p at the dies
(optionally capped: tau = min(mu*p, k), k = sigma/sqrt(3)).

Method (Kobayashi, Oh & Altan, rigid-(visco)plastic flow formulation)
-------------------------------------------------------------------
* Axisymmetric quarter: 0 <= r, 0 <= z <= h/2. Symmetry plane z = 0 (w = 0), axis
  r = 0 (u = 0). The die plane z = h/2 moves down with unit speed (w = -1) relative to
  the symmetry plane, so the full height shrinks by 2*dt per unit time.
* Structured mesh of 4-node bilinear quads (nr x nz elements). The functional
      Pi(v) = int sigma * sqrt(edot^T D edot + e0^2) dV + Kp/2 int edot_v^2 dV + Phi_f
  (dV = 2 pi r dA) is minimised over the velocity field: deviatoric term with 2x2
  Gauss points, the incompressibility penalty (Kp = 1e6 * sigma/edot_mean) with
  1-point reduced integration. D gives edot_bar^2 = 2/3 edot'_ij edot'_ij.
  e0 = 1e-3 * edot_mean is the cut-off (smooth regularisation) for rigid zones.
* Friction: on die-contact nodes w = -1 is prescribed; the radial velocity is free and
  loaded by the nodal friction force  f = -mu*N*(2/pi)*atan(u/u0)  (derived from the
  convex potential Phi_f), N the nodal normal reaction of the previous iteration
  (= -dPi_int/dw at that node; it already contains the 2 pi r weighting). For the
  capped variant mu*N is replaced by min(mu*N, k*A_node), A_node the lumped nodal
  contact area (2 pi r weighted).
* Nonlinear solution: Newton-Raphson on the (strictly convex, for fixed N) functional
  with a backtracking (Armijo) line search; N is updated every iteration; converged when
  the relative velocity correction < 1e-8 and the relative change of N < 1e-6.
  The Hessian is block-tridiagonal for the row-wise numbered structured mesh and is
  solved with a block Thomas algorithm (plain numpy).
* Updated Lagrangian: each step reduces the total height by --dh (default 0.5 % of
  h0); the geometry is advanced with the mid-step velocity (predictor-corrector, a
  second solve at the mid-step geometry; --euler gives plain forward Euler, whose
  O(dh) volume loss shows up directly in the force ratio). Free-surface nodes that reach the die plane are
  snapped to it and become contact nodes (fold-over); contact nodes with a tensile
  reaction are released.
* Force: F = sum of the die-node reactions N (they already include 2 pi r), in kN
  (GPa * mm^2). Ratio = F h / (sigma(ln(h0/h)) V), V = pi R0^2 h0.

Validation (see /tmp/upset_fe_report.md): mu = 0 homogeneity, mesh convergence,
u0 dependence, comparison with the slab estimate 1 + mu D/(3h), and equilibrium
(die force vs. the sum of the symmetry-plane nodal reactions; also the integral of
the element sigma_z over the symmetry-plane row, an independent stress-based check).

Validation results obtained with this file (details in the report):
  mu=0: ratio - 1 = -1e-5 at 50 % (10x10 and 20x20), side radius uniform to 1e-12 mm,
  radius = R0 sqrt(h0/h) to 1e-5 mm. mu=0.1: 20x20 -> 40x40 change <= 0.08 %,
  FE vs slab -0.2 .. +0.6 %. u0 1e-3 -> 1e-2: -0.06 % (mu=0.1), <= 0.3 % (mu=0.3).
  Die force vs symmetry-plane reactions: < 1e-8 relative; vs sigma_z integral of the
  first element row: < 2e-3 (10x10), < 3e-4 (40x40).
  Free-surface fold-over (mu=0.3 from ~13 % reduction on 40x40) makes the force jump
  by ~1-3 % each time a node is caught; the reported 'ratio_smoothed' is a local
  least-squares line over +-2.5 % reduction.

Usage: python bench/upset_reference.py --mesh 20 --mu 0.1 --out res.json
       (--cap, --u0, --dh, --grade, --e0fac, --kpfac, --euler, --reductions; see --help)
"""
import argparse
import json
import time

import numpy as np

R0, H0 = 6.0, 6.0
VOL = np.pi * R0 ** 2 * H0
GP = np.array([-1.0, 1.0]) / np.sqrt(3.0)
DMAT = (2.0 / 3.0) * np.array([[2 / 3, -1 / 3, -1 / 3, 0], [-1 / 3, 2 / 3, -1 / 3, 0],
                               [-1 / 3, -1 / 3, 2 / 3, 0], [0, 0, 0, 0.5]])
CVEC = np.array([1.0, 1.0, 1.0, 0.0])


def flow_stress(eps):
    return 0.5 + 0.002 * eps


def make_mesh(nr, nz, grade=0.0):
    """Nodes numbered row by row (r fastest); returns coords (nn,2), conn (ne,4).

    grade a: coordinates s + a s (1 - s) (s uniform in [0,1]) refine towards the rim
    r = R0 and the die z = h0/2 (end elements (1-a) times the uniform size)."""
    sr = np.linspace(0.0, 1.0, nr + 1)
    sz = np.linspace(0.0, 1.0, nz + 1)
    r = R0 * (sr + grade * sr * (1 - sr))
    z = H0 / 2 * (sz + grade * sz * (1 - sz))
    R, Z = np.meshgrid(r, z)
    X = np.column_stack([R.ravel(), Z.ravel()])
    conn = []
    for j in range(nz):
        for i in range(nr):
            n0 = j * (nr + 1) + i
            conn.append([n0, n0 + 1, n0 + nr + 2, n0 + nr + 1])
    return X, np.array(conn)


def shape_grad(xi, eta):
    N = 0.25 * np.array([(1 - xi) * (1 - eta), (1 + xi) * (1 - eta),
                         (1 + xi) * (1 + eta), (1 - xi) * (1 + eta)])
    dN = 0.25 * np.array([[-(1 - eta), (1 - eta), (1 + eta), -(1 + eta)],
                          [-(1 - xi), -(1 + xi), (1 + xi), (1 - xi)]])
    return N, dN


def bmat(Xe, xi, eta):
    """Axisymmetric B (ne,4,8) for strain rates [e_r, e_z, e_theta, gamma_rz] and weight."""
    N, dN = shape_grad(xi, eta)
    J = np.einsum('ak,ekb->eab', dN, Xe)  # (ne,2,2): d(r,z)/d(xi,eta)
    det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    if np.any(det <= 0):
        raise RuntimeError('element inverted')
    Jinv = np.stack([np.stack([J[:, 1, 1], -J[:, 0, 1]], -1),
                     np.stack([-J[:, 1, 0], J[:, 0, 0]], -1)], -2) / det[:, None, None]
    dNx = np.einsum('eab,bk->eak', Jinv, dN)  # (ne,2,4): d/dr, d/dz
    r = Xe[:, :, 0] @ N
    ne = Xe.shape[0]
    B = np.zeros((ne, 4, 8))
    B[:, 0, 0::2] = dNx[:, 0]
    B[:, 1, 1::2] = dNx[:, 1]
    B[:, 2, 0::2] = N[None, :] / r[:, None]
    B[:, 3, 0::2] = dNx[:, 1]
    B[:, 3, 1::2] = dNx[:, 0]
    return B, det * 2.0 * np.pi * r


class Geometry:
    """Per-step B matrices and weights (the geometry is frozen within a step)."""

    def __init__(self, X, conn):
        Xe = X[conn]
        self.Bg, self.Wg = [], []
        for eta in GP:
            for xi in GP:
                B, W = bmat(Xe, xi, eta)
                self.Bg.append(B)
                self.Wg.append(W)
        self.Bg = np.stack(self.Bg, 1)  # (ne,4gp,4,8)
        self.Wg = np.stack(self.Wg, 1)  # (ne,4gp)
        self.Bc, self.Wc = bmat(Xe, 0.0, 0.0)
        self.Wc = self.Wc * 4.0
        self.edofs = np.stack([2 * conn, 2 * conn + 1], -1).reshape(len(conn), 8)
        self.bc_c = np.einsum('i,eik->ek', CVEC, self.Bc)  # volumetric row (ne,8)


def element_rates(geo, v):
    ve = v[geo.edofs]
    e = np.einsum('egik,ek->egi', geo.Bg, ve)
    ev = np.einsum('ek,ek->e', geo.bc_c, ve)
    return e, ev


def internal(geo, v, sig, e0, Kp, need_hess=True):
    """Energy, internal force vector (elementwise) and element Hessians."""
    e, ev = element_rates(geo, v)
    De = np.einsum('ij,egj->egi', DMAT, e)
    eb2 = np.einsum('egi,egi->eg', e, De)
    ebe = np.sqrt(eb2 + e0 ** 2)
    s = sig[:, None] / ebe  # (ne,4)
    energy = np.sum(sig[:, None] * ebe * geo.Wg) + 0.5 * Kp * np.sum(ev ** 2 * geo.Wc)
    stress = s[:, :, None] * De  # deviatoric stress (ne,4,4)
    fe = np.einsum('egik,egi,eg->ek', geo.Bg, stress, geo.Wg) + (Kp * ev * geo.Wc)[:, None] * geo.bc_c
    if not need_hess:
        return energy, fe, None
    Dt = DMAT[None, None] - De[:, :, :, None] * De[:, :, None, :] / ebe[:, :, None, None] ** 2
    Dt = Dt * (s * geo.Wg)[:, :, None, None]
    Ke = np.einsum('egik,egij,egjl->ekl', geo.Bg, Dt, geo.Bg)
    Ke += (Kp * geo.Wc)[:, None, None] * geo.bc_c[:, :, None] * geo.bc_c[:, None, :]
    return energy, fe, Ke


def assemble_vec(geo, fe, ndof):
    return np.bincount(geo.edofs.ravel(), fe.ravel(), minlength=ndof)


def assemble_blocks(geo, Ke, m, nrow):
    """Block-tridiagonal storage: blk[i] = [A_i | B_i] (m x 2m), rows of node-row i."""
    d = geo.edofs
    ra, rb = d[:, :, None] // m, d[:, None, :] // m
    ia, ib = d[:, :, None] % m, d[:, None, :] % m
    ra, rb = np.broadcast_arrays(ra, rb)
    ia, ib = np.broadcast_arrays(ia, ib)
    keep = rb >= ra
    idx = (ra * m + ia) * (2 * m) + (rb - ra) * m + ib
    blk = np.bincount(idx[keep], Ke[keep], minlength=nrow * m * 2 * m)
    return blk.reshape(nrow, m, 2 * m)


def block_solve(blk, rhs, fixed, m):
    """Solve the symmetric block-tridiagonal system with fixed DOFs (zero increment)."""
    nrow = blk.shape[0]
    A = blk[:, :, :m].copy()
    Bu = blk[:, :, m:].copy()
    b = rhs.reshape(nrow, m).copy()
    fx = fixed.reshape(nrow, m)
    for i in range(nrow):
        f = fx[i]
        A[i][f, :] = 0.0
        A[i][:, f] = 0.0
        A[i][f, f] = 1.0
        Bu[i][f, :] = 0.0
        if i > 0:
            Bu[i - 1][:, f] = 0.0
        b[i][f] = 0.0
    # block Thomas (forward elimination)
    Dinv_B, y = [], []
    Dm = A[0]
    for i in range(nrow):
        if i > 0:
            Dm = A[i] - Bu[i - 1].T @ Dinv_B[i - 1]
            bi = b[i] - Bu[i - 1].T @ y[i - 1]
        else:
            bi = b[0]
        L = np.linalg.cholesky(Dm)
        sol = np.linalg.solve(L.T, np.linalg.solve(L, np.column_stack([Bu[i], bi])))
        Dinv_B.append(sol[:, :m])
        y.append(sol[:, m])
    x = [None] * nrow
    x[-1] = y[-1]
    for i in range(nrow - 2, -1, -1):
        x[i] = y[i] - Dinv_B[i] @ x[i + 1]
    return np.concatenate(x)


def armijo(energy, v, dv, E0, slope, halvings):
    """Backtracking (Armijo) line search along the Newton step dv from v: the first of
    alpha = 1, 1/2, ... (at most `halvings` tries) with energy(v + alpha dv) <= E0 +
    1e-4 alpha slope (slope = gradient . dv). Returns alpha and the new field."""
    alpha = 1.0
    for _ in range(halvings):
        vt = v + alpha * dv
        if energy(vt) <= E0 + 1e-4 * alpha * slope:
            break
        alpha *= 0.5
    return alpha, vt


def friction_pot(u, muN, u0):
    a = u / u0
    return np.sum(muN * (2 / np.pi) * (u * np.arctan(a) - 0.5 * u0 * np.log1p(a * a)))


class Model:
    def __init__(self, nr, nz, mu, u0, cap, dh, e0fac=1e-3, kpfac=1e6, grade=0.0):
        self.nr, self.nz, self.mu, self.u0, self.cap = nr, nz, mu, u0, cap
        self.dh, self.e0fac, self.kpfac = dh, e0fac, kpfac
        self.X, self.conn = make_mesh(nr, nz, grade)
        self.nn = len(self.X)
        self.ndof = 2 * self.nn
        self.m = 2 * (nr + 1)
        self.nrow = nz + 1
        self.eps = np.zeros(len(self.conn))  # element equivalent plastic strain
        ids = np.arange(self.nn).reshape(nz + 1, nr + 1)
        self.axis = ids[:, 0]
        self.sym = ids[0, :]
        # boundary path from the axis along the die face, then down the free surface
        self.bpath = np.concatenate([ids[nz, :], ids[nz - 1::-1, nr]])
        self.contact = np.zeros(self.nn, bool)
        self.contact[ids[nz, :]] = True
        self.h = H0
        self.v = np.zeros(self.ndof)
        self.v[1::2] = -self.X[:, 1] / (H0 / 2)  # homogeneous initial guess
        self.v[0::2] = 0.5 * self.X[:, 0] / (H0 / 2)
        self.N = np.zeros(self.nn)
        self.n_unconverged = 0

    def fixed_mask(self):
        fx = np.zeros(self.ndof, bool)
        fx[2 * self.axis] = True
        fx[2 * self.sym + 1] = True
        fx[2 * np.where(self.contact)[0] + 1] = True
        return fx

    def nodal_area(self):
        """Lumped 2 pi r-weighted contact area of each contact node."""
        A = np.zeros(self.nn)
        path = self.bpath
        for a, b in zip(path[:-1], path[1:]):
            if self.contact[a] and self.contact[b]:
                ra, rb = self.X[a, 0], self.X[b, 0]
                L = abs(rb - ra)
                A[a] += 2 * np.pi * L * (2 * ra + rb) / 6
                A[b] += 2 * np.pi * L * (ra + 2 * rb) / 6
        return A

    def muN(self, N):
        cn = np.where(self.contact)[0]
        val = self.mu * np.maximum(N[cn], 0.0)
        if self.cap:
            k = flow_stress(np.log(H0 / self.h)) / np.sqrt(3)
            val = np.minimum(val, k * self.area[cn])
        return cn, val

    def solve_step(self, maxit=200, tol=1e-8):
        geo = Geometry(self.X, self.conn)
        self.geo = geo
        emean = 2.0 / self.h
        sig = flow_stress(self.eps)
        e0 = self.e0fac * emean
        Kp = self.kpfac * 0.5 / emean
        fixed = self.fixed_mask()
        self.area = self.nodal_area()
        v = self.v.copy()
        v[fixed] = 0.0
        v[2 * np.where(self.contact)[0] + 1] = -1.0
        N = self.N.copy()
        Nprev = None
        for it in range(maxit):
            cn, mN = self.muN(N)
            E, fe, Ke = internal(geo, v, sig, e0, Kp)
            g = assemble_vec(geo, fe, self.ndof)
            # reactions from the internal force at prescribed die DOFs
            Nnew = np.zeros(self.nn)
            Nnew[cn] = -g[2 * cn + 1]
            uc = v[2 * cn]
            g[2 * cn] += mN * (2 / np.pi) * np.arctan(uc / self.u0)
            blk = assemble_blocks(geo, Ke, self.m, self.nrow)
            hf = mN * (2 / np.pi) * self.u0 / (self.u0 ** 2 + uc ** 2)
            rows, cols = (2 * cn) // self.m, (2 * cn) % self.m
            blk[rows, cols, cols] += hf
            gr = g.copy()
            gr[fixed] = 0.0
            dv = block_solve(blk, -gr, fixed, self.m)
            # Armijo backtracking on the convex functional (N frozen)
            alpha, v = armijo(lambda w: internal(geo, w, sig, e0, Kp, need_hess=False)[0]
                              + friction_pot(w[2 * cn], mN, self.u0),
                              v, dv, E + friction_pot(uc, mN, self.u0), gr @ dv, 30)
            dN = np.max(np.abs(Nnew - N)) / max(np.max(np.abs(Nnew)), 1e-30)
            # lagged reactions; under-relaxed only if the plain update stalls (> 100 its)
            N = Nnew if it < 100 else N + 0.5 * (Nnew - N)
            dvn = alpha * np.max(np.abs(dv)) / np.max(np.abs(v))
            if dvn < tol and dN < 1e-6 and it > 0:
                break
        else:
            self.n_unconverged += 1
            print(f'  warning: not converged dv={dvn:.2e} dN={dN:.2e} (h={self.h:.4f})')
        # final reactions at the converged field
        E, fe, _ = internal(geo, v, sig, e0, Kp, need_hess=False)
        g = assemble_vec(geo, fe, self.ndof)
        self.v, self.g, self.iters = v, g, it + 1
        self.N = np.zeros(self.nn)
        self.N[cn] = -g[2 * cn + 1]
        return it + 1

    def diagnostics(self):
        cn = np.where(self.contact)[0]
        F = np.sum(-self.g[2 * cn + 1])
        Fsym = np.sum(self.g[2 * self.sym + 1])
        # stress-based: int sigma_z dA over the first element row, at its centre
        geo = self.geo
        sig = flow_stress(self.eps)
        e, ev = element_rates(geo, self.v)
        emean = 2.0 / self.h
        ebe = np.sqrt(np.einsum('egi,ij,egj->eg', e, DMAT, e) + (self.e0fac * emean) ** 2)
        De = np.einsum('ij,egj->egi', DMAT, e)
        sz = (sig[:, None] * De[:, :, 1] / ebe).mean(1)  # deviatoric sigma_z
        sz = sz + self.kpfac * 0.5 / emean * ev  # + mean stress (penalty)
        row0 = np.arange(self.nr)
        Xe = self.X[self.conn[row0]]
        r1, r2 = Xe[:, 0, 0], Xe[:, 1, 0]
        Fstress = -np.sum(sz[row0] * np.pi * (r2 ** 2 - r1 ** 2))
        # geometry
        free = np.array([n for n in self.bpath if not self.contact[n]], int)
        rc = np.max(self.X[cn, 0])
        rfree = np.max(self.X[free, 0]) if len(free) else rc
        muN = self.mu * self.N[cn]
        k = flow_stress(np.log(H0 / self.h)) / np.sqrt(3)
        area = self.nodal_area()[cn]
        ok = area > 0
        tau_over_k = np.max(muN[ok] / area[ok]) / k if np.any(ok) else 0.0
        rside = self.X[self.bpath[self.nr:], 0]  # corner node and the initial side surface
        return dict(F=F, Fsym=Fsym, Fstress=Fstress, rc=rc, bulge=max(rfree - rc, 0.0),
                    r_spread=float(rside.max() - rside.min()),
                    rmax=max(rfree, rc), ncontact=int(len(cn)),
                    tensile=int(np.sum(self.N[cn] < 0)), max_muN_over_kA=tau_over_k)

    def update(self, midpoint=True):
        """Advance the geometry by one height step dh.

        midpoint=True: 2nd-order predictor-corrector (solve again at the mid-step
        geometry and advance with that velocity); False: forward Euler.
        """
        dt = 0.5 * self.dh  # half-height decrement (die speed 1)
        X0 = self.X.copy()
        h0 = self.h
        if midpoint:
            self.X = X0 + 0.5 * dt * self.v.reshape(-1, 2)
            self.h = h0 - 0.5 * self.dh
            self.X[self.contact, 1] = self.h / 2
            self.solve_step()
        e, _ = element_rates(self.geo, self.v)
        eb = np.sqrt(np.einsum('egi,ij,egj->eg', e, DMAT, e)).mean(1)
        self.eps += eb * dt
        self.X = X0 + dt * self.v.reshape(-1, 2)
        self.h = h0 - self.dh
        ztop = self.h / 2
        cn = self.contact
        self.X[cn, 1] = ztop
        # fold-over: free-surface nodes reaching the die plane
        onb = np.zeros(self.nn, bool)
        onb[self.bpath] = True
        newc = (~cn) & onb & (self.X[:, 1] >= ztop - 1e-9 * H0)
        if np.any(newc):
            self.X[newc, 1] = ztop
            self.contact |= newc
        return int(np.sum(newc))

    def release(self):
        """Release contact nodes with a tensile reaction (never the axis node)."""
        rel = self.contact & (self.N < 0)
        rel[self.axis] = False
        if np.any(rel):
            self.contact &= ~rel
        return int(np.sum(rel))


def slab(mu, h):
    A = VOL / h
    D = 2 * np.sqrt(A / np.pi)
    return 1 + mu * D / (3 * h)


def run(nr, nz, mu, u0, cap, dh, reductions, e0fac=1e-3, kpfac=1e6, midpoint=True, grade=0.0,
        verbose=True):
    model = Model(nr, nz, mu, u0, cap, dh, e0fac, kpfac, grade)
    targets = {round(rd, 6): None for rd in reductions}
    out, hist = [], []
    nsteps = int(round(max(reductions) * H0 / dh))
    t0 = time.time()
    folded = released = 0
    for step in range(nsteps + 1):
        its = model.solve_step()
        for _ in range(5):  # re-solve if contact nodes release
            nrel = model.release()
            released += nrel
            if not nrel:
                break
            its += model.solve_step()
        red = (H0 - model.h) / H0
        key = round(red, 6)
        d = model.diagnostics()
        sigm = flow_stress(np.log(H0 / model.h))
        ratio = d['F'] * model.h / (sigm * VOL)
        hist.append(dict(reduction=red, ratio=ratio, contact_radius=d['rc'], bulge=d['bulge'],
                         n_contact=d['ncontact'], iters=its))
        if key in targets:
            rec = dict(reduction=red, h=model.h, ratio=ratio, slab=slab(mu, model.h),
                       fe_over_slab_minus_1=ratio / slab(mu, model.h) - 1,
                       force_kN=d['F'], sigma=sigm,
                       equil_sym_rel=d['Fsym'] / d['F'] - 1,
                       equil_stress_rel=d['Fstress'] / d['F'] - 1,
                       contact_radius=d['rc'], bulge=d['bulge'], r_max=d['rmax'],
                       side_radius_spread=d['r_spread'],
                       n_contact=d['ncontact'], folded_nodes=folded, released_nodes=released,
                       max_muN_over_kA=d['max_muN_over_kA'],
                       volume_rel=2 * np.sum(model.geo.Wc) / VOL - 1,
                       iters=its, unconverged_steps=model.n_unconverged, time_s=time.time() - t0)
            out.append(rec)
            if verbose:
                print(f"  red={red:.2f} ratio={ratio:.5f} slab={rec['slab']:.5f} "
                      f"d={rec['fe_over_slab_minus_1']:+.4f} rc={d['rc']:.4f} bulge={d['bulge']:.4f} "
                      f"eqS={rec['equil_sym_rel']:+.1e} eqSig={rec['equil_stress_rel']:+.1e} "
                      f"dV={rec['volume_rel']:+.1e} fold={folded} rel={released} nc={d['ncontact']} it={its} t={rec['time_s']:.1f}s", flush=True)
        if step < nsteps:
            folded += model.update(midpoint)
    smooth_history(out, hist)
    out[-1]['final_mesh'] = dict(X=model.X.round(6).tolist(), contact=np.where(model.contact)[0].tolist())
    return out, hist, time.time() - t0


def smooth_history(out, hist, half_window=0.025):
    """Fold-over makes the force jump each time a node is caught by the die. Besides the
    value at the target step, give a least-squares straight-line fit of the ratio over
    reduction +-half_window (one-sided at the end of the run)."""
    red = np.array([h['reduction'] for h in hist])
    rat = np.array([h['ratio'] for h in hist])
    for rec in out:
        sel = np.abs(red - rec['reduction']) <= half_window + 1e-9
        c = np.polyfit(red[sel] - rec['reduction'], rat[sel], 1)
        rec['ratio_smoothed'] = float(c[1])
        rec['ratio_window_minmax'] = [float(rat[sel].min()), float(rat[sel].max())]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--mesh', type=int, default=10, help='elements per side (nr = nz = N)')
    ap.add_argument('--nr', type=int, default=None)
    ap.add_argument('--nz', type=int, default=None)
    ap.add_argument('--mu', type=float, default=0.1)
    ap.add_argument('--u0', type=float, default=1e-3, help='friction regularisation / die speed')
    ap.add_argument('--cap', action='store_true', help='tau = min(mu p, k)')
    ap.add_argument('--dh', type=float, default=0.005, help='height step / h0')
    ap.add_argument('--e0fac', type=float, default=1e-3)
    ap.add_argument('--kpfac', type=float, default=1e6)
    ap.add_argument('--grade', type=float, default=0.0, help='mesh refinement towards the rim corner')
    ap.add_argument('--euler', action='store_true', help='forward Euler instead of midpoint')
    ap.add_argument('--reductions', type=str, default='0.1,0.2,0.3,0.4,0.5')
    ap.add_argument('--out', type=str, default=None)
    a = ap.parse_args()
    nr = a.nr or a.mesh
    nz = a.nz or a.mesh
    reds = [float(x) for x in a.reductions.split(',')]
    print(f'mesh {nr}x{nz} mu={a.mu} u0={a.u0} cap={a.cap} dh={a.dh}', flush=True)
    res, hist, wall = run(nr, nz, a.mu, a.u0, a.cap, a.dh * H0, reds, a.e0fac, a.kpfac, not a.euler,
                         a.grade)
    print(f'wall {wall:.1f} s')
    if a.out:
        with open(a.out, 'w') as f:
            json.dump(dict(nr=nr, nz=nz, mu=a.mu, u0=a.u0, cap=a.cap, dh=a.dh, e0fac=a.e0fac,
                           kpfac=a.kpfac, grade=a.grade, midpoint=not a.euler, wall_s=wall, results=res, history=hist), f, indent=1)


if __name__ == '__main__':
    main()
