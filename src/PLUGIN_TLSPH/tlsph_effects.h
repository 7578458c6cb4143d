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

namespace TLSPH {

// Artificial viscosity, Eq. 13-14, half of the pair's force on i from i's side.
// dx = x_j - x_i, dv = v_j - v_i, r = |dx|, dw = W'(|X_ij|) <= 0, h the support radius.
// Acts only on approaching pairs (dv . dx < 0) as Eq. 14 says; repulsive along dx.
inline Vec3 viscosity_force(const Vec3 &dx, const Vec3 &dv, double r, double dw, double h,
                            double mi, double mj, double rho_i, double c, double q1, double q2)
{
  const double vr = dv.dot(dx);
  if (vr >= 0.0) return Vec3::Zero();
  const double eta = h * vr / (r * r + 0.01 * h * h);       // eta_ij of Eq. 14
  const double pi = (-q1 * c * eta + q2 * eta * eta) / rho_i;
  return (0.5 * mi * mj * pi * dw / r) * dx;                 // -m_i m_j Pi grad_i W, halved
}

// Hourglass control, Eq. 16-18, this side's half: error of the ideal separation F_i X_ij
// projected on the current bond, restoring force along the bond of magnitude
// Hg/4 E V_i V_j W |(F_i X_ij - x_ij) . e| / |X_ij|^2.
inline Vec3 hourglass_force(const Mat3 &Fi, const Vec3 &dX, const Vec3 &dx, double r,
                            double coeff_vvw)
{
  const Vec3 eps = Fi * dX - dx;              // Eq. 16-17, this side
  const double proj = eps.dot(dx) / r;
  return (-coeff_vvw * proj / (dX.squaredNorm() * r)) * dx;    // Eq. 18
}

// Hourglass control in plastic flow: once a particle flows plastically, the non-affine
// part of the bond motion is damped instead of resisted elastically (an elastic penalty
// of stiffness Hg E would oppose the flow itself). This side's half: the rate of the
// error of Eq. 17, F-dot_i X_ij - v_ij, projected on the bond, with the coefficient
// Hg/4 rho0 c0 V_i V_j W / |X_ij| (force per unit velocity).
inline Vec3 hourglass_viscous_force(const Mat3 &Fdi, const Vec3 &dX, const Vec3 &dx,
                                    const Vec3 &dv, double r, double coeff_vvw)
{
  const double proj = (Fdi * dX - dv).dot(dx) / r;
  return (-coeff_vvw * proj / (dX.norm() * r)) * dx;
}

}    // namespace TLSPH
#endif
