/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: per-bond effects of pair tlsph, one small unit each.
   Each is evaluated once per bond from the side of the bond's owner i with that side's
   data only and applied as +f to i and -f to j, so linear momentum holds to round-off.
   The two sides of a pair each contribute half, which for the hourglass term sums to
   exactly Eq. 17-18 with the symmetric error (F_i + F_j)/2 X_ij - x_ij.
------------------------------------------------------------------------- */
#ifndef TLSPH_EFFECTS_H
#define TLSPH_EFFECTS_H

#include "tlsph_tensor.h"

#include <algorithm>
#include <cmath>

namespace TLSPH {

// Artificial viscosity, Eq. 13-14, half of the pair's force on i from i's side.
// dx = x_j - x_i, dv = v_j - v_i, r2 = |dx|^2, dw = W'(|X_ij|) <= 0, h the support radius,
// vol_i = m_i / rho_i the current volume of i. Acts only on approaching pairs
// (dv . dx < 0) as Eq. 14 says; repulsive along dx. With Pi = eta (-q1 c + q2 eta) / rho_i
// the force -m_i m_j Pi grad_i W / 2 is vol_i m_j (-q1 c + q2 eta) (eta / r) dw dx / 2.
// With rate, also its damping rate over r^2 for the step limit, for every bond: the force
// on i per unit approach speed along the bond (the tangent in the q2 term) over r^2,
// 0.5 vol_i m_j (q1 c + 2 q2 abs(eta)) h abs(dw) / (r (r^2 + 0.01 h^2)).
// viscosity_factor gives that force as a factor along the bond, f = s dx, from the bond's
// scalars alone (vr = dv . dx): without branches, so that a loop over a particle's bonds
// vectorises; the root and division are evaluated for receding pairs too, and their
// factor is 0. viscosity_force is the force itself.
inline double viscosity_factor(double r2, double vr, double dw, double h, double vol_i,
                               double mj, double c, double q1, double q2, double &rate)
{
  const double r = std::sqrt(r2), inv = 1.0 / ((r2 + 0.01 * h * h) * r);
  const double eta_r = h * std::min(vr, 0.0) * inv;    // eta_ij of Eq. 14, over r
  const double half = 0.5 * vol_i * mj * dw;
  rate = -half * (q1 * c - 2.0 * q2 * eta_r * r) * h * inv;
  return half * (-q1 * c + q2 * eta_r * r) * eta_r;
}

// the same factor without the rate, for a step whose limit is not measured (inlined, the
// rate's arithmetic is dead and goes)
inline double viscosity_factor(double r2, double vr, double dw, double h, double vol_i,
                               double mj, double c, double q1, double q2)
{
  double unused;
  return viscosity_factor(r2, vr, dw, h, vol_i, mj, c, q1, q2, unused);
}

inline Vec3 viscosity_force(const Vec3 &dx, const Vec3 &dv, double r2, double dw, double h,
                            double vol_i, double mj, double c, double q1, double q2,
                            double *rate = nullptr)
{
  double rt;
  const double s = viscosity_factor(r2, dv.dot(dx), dw, h, vol_i, mj, c, q1, q2, rt);
  if (rate) *rate = rt;
  return s * dx;
}

// Viscosity switch: the volumetric share of particle i's rate of deformation D = sym(L),
// |tr D| / (|tr D| + |dev D| + 1e-4 c/h). Near 1 in a compression front or shock, near 0 in
// isochoric (plastic) flow, where the viscosity of Eq. 13 would only act as a shear
// viscosity of order q1 rho c h and take its share of the press work. Objective: D is.
inline double viscosity_switch(const Mat3 &L, double c, double h)
{
  const Mat3 D = 0.5 * (L + L.transpose());
  const double tr = std::abs(D.trace());
  return tr / (tr + deviator(D).norm() + 1.0e-4 * c / h);
}

// Hourglass control, Eq. 16-18, this side's half: error of the ideal separation F_i X_ij
// projected on the current bond, restoring force along the bond of magnitude
// Hg/4 E V_i V_j W |(F_i X_ij - x_ij) . e| / |X_ij|^2 (r2 = |x_ij|^2). coeff_vvw_l is
// Hg/4 E V_i V_j W / |X_ij|, the per-bond constant the viscous form below needs whole.
inline Vec3 hourglass_force(const Mat3 &Fi, const Vec3 &dX, const Vec3 &dx, double r2,
                            double coeff_vvw_l)
{
  const Vec3 eps = Fi * dX - dx;              // Eq. 16-17, this side
  return (-coeff_vvw_l * eps.dot(dx) / (std::sqrt(dX.squaredNorm()) * r2)) * dx;    // Eq. 18
}

// Hourglass control in plastic flow: once a particle flows plastically, the non-affine
// part of the bond motion is damped instead of resisted elastically (an elastic penalty
// of stiffness Hg E would oppose the flow itself). This side's half: the rate of the
// error of Eq. 17, F-dot_i X_ij - v_ij, projected on the bond, with the coefficient
// coeff_vvw_l = Hg/4 rho0 c0 V_i V_j W / |X_ij| (force per unit velocity; a per-bond constant,
// so no root here). With rate, also its damping rate over r^2 for the step limit: that
// coefficient over r^2.
inline Vec3 hourglass_viscous_force(const Mat3 &Fdi, const Vec3 &dX, const Vec3 &dx,
                                    const Vec3 &dv, double r2, double coeff_vvw_l,
                                    double *rate = nullptr)
{
  const double e_dx = (Fdi * dX - dv).dot(dx), inv = 1.0 / r2;
  if (rate) *rate = coeff_vvw_l * inv;
  return (-coeff_vvw_l * e_dx * inv) * dx;
}

}    // namespace TLSPH
#endif
