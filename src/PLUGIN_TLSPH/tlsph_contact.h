/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the contact law shared by fix tlsph/die and fix tlsph/selfcontact.
   Hertz-type penalty with MACHDYN's constant (Manson 2019 Table 4: E_c, H_p):
     f_H(delta) = 16/15 E_c sqrt(R) delta^(3/2)
   Hertz's law assumes delta << R. Beyond delta_s = R/5 (0.1 l0 at H_p = 1) the penalty
   stiffens so that a fast impact cannot push a particle deep into the surface:
     f(delta) = f_H(delta) (1 + ((delta - delta_s) / delta_s)^2),  delta > delta_s
   (continuous with its slope at delta_s, twice f_H at 2 delta_s); k = df/d(delta);
   U = integral of f d(delta), the elastic energy stored in the contact.
   Plus an optional damping term -2 zeta sqrt(m k) v_n (f >= 0: contact never pulls).
------------------------------------------------------------------------- */
#ifndef TLSPH_CONTACT_H
#define TLSPH_CONTACT_H

#include <algorithm>
#include <cmath>

namespace TLSPH {

constexpr double CONTACT_STIFFEN = 0.2;    // delta_s / R
constexpr double CONTACT_GAIN = 3.0;       // f / f_H = 1 + 3 x^2, x = delta / delta_s - 1

// Hertz's force f_H, without the stiffening
inline double hertz_plain(double Ec, double R, double delta)
{
  return 16.0 / 15.0 * Ec * std::sqrt(R) * delta * std::sqrt(delta);
}

// elastic normal force f at overlap delta for contact radius R
inline double hertz_elastic(double Ec, double R, double delta)
{
  const double x = std::max(delta / (CONTACT_STIFFEN * R) - 1.0, 0.0);
  return hertz_plain(Ec, R, delta) * (1.0 + CONTACT_GAIN * x * x);
}

// contact stiffness k = df/d(delta)
inline double hertz_stiffness(double Ec, double R, double delta)
{
  const double k_h = 1.6 * Ec * std::sqrt(R * delta), ds = CONTACT_STIFFEN * R;
  if (delta <= ds) return k_h;
  const double x = (delta - ds) / ds;
  return k_h * (1.0 + CONTACT_GAIN * x * x) + hertz_plain(Ec, R, delta) * 2.0 * CONTACT_GAIN * x / ds;
}

// stored elastic energy U(delta) = int_0^delta f: f_H = c delta^(3/2) and
// f - f_H = 3 c delta^(3/2) (delta/ds - 1)^2 (beyond ds) integrate in closed form
inline double hertz_energy(double Ec, double R, double delta)
{
  const double c = 16.0 / 15.0 * Ec * std::sqrt(R), ds = CONTACT_STIFFEN * R;
  auto g = [ds](double d) {    // int d^(3/2) (d/ds - 1)^2 = G(d)
    const double u5 = d * d * std::sqrt(d);
    return u5 * (2.0 / 9.0 * d * d / (ds * ds) - 4.0 / 7.0 * d / ds + 0.4);
  };
  double u = 0.4 * c * delta * delta * std::sqrt(delta);
  if (delta > ds) u += CONTACT_GAIN * c * (g(delta) - g(ds));
  return u;
}

// normal force for overlap delta, approach speed vn (positive when separating), mass m
inline double hertz_force(double Ec, double R, double delta, double zeta, double m, double vn)
{
  const double f_el = hertz_elastic(Ec, R, delta);
  const double f_d = zeta > 0.0 ? -2.0 * zeta * std::sqrt(m * hertz_stiffness(Ec, R, delta)) * vn : 0.0;
  return std::max(f_el + f_d, 0.0);
}

}    // namespace TLSPH
#endif
