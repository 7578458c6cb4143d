/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the contact law shared by fix tlsph/die and fix tlsph/selfcontact.
   Hertz-type penalty with MACHDYN's constant (Manson 2019 Table 4: E_c, H_p):
     f(delta) = 16/15 E_c sqrt(R) delta^(3/2),  k = df/d(delta) = 8/5 E_c sqrt(R delta)
   plus an optional damping term -2 zeta sqrt(m k) v_n (f >= 0: contact never pulls).
------------------------------------------------------------------------- */
#ifndef TLSPH_CONTACT_H
#define TLSPH_CONTACT_H

#include <algorithm>
#include <cmath>

namespace TLSPH {

// contact stiffness at overlap delta for contact radius R
inline double hertz_stiffness(double Ec, double R, double delta)
{
  return 1.6 * Ec * std::sqrt(R * delta);
}

// normal force for overlap delta, approach speed vn (positive when separating), mass m
inline double hertz_force(double Ec, double R, double delta, double zeta, double m, double vn)
{
  const double f_el = 16.0 / 15.0 * Ec * std::sqrt(R) * delta * std::sqrt(delta);
  const double f_d = zeta > 0.0 ? -2.0 * zeta * std::sqrt(m * hertz_stiffness(Ec, R, delta)) * vn : 0.0;
  return std::max(f_el + f_d, 0.0);
}

}    // namespace TLSPH
#endif
