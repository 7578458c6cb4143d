/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: EOS sub-models of pair tlsph (pair_coeff ... eos NAME ...).
   Each gives the pressure p (compression positive) from the total volume ratio J to the
   initial configuration, so volume never drifts during plastic flow (and, for the shock
   EOS, from the specific internal energy e the particle's plastic heating added), and
   the stored volumetric energy W(J) per initial volume with p = -dW/dJ at e = 0, W(1) = 0.
   bulk(in) is the stiffness dp/d(1 - J) at J = 1, which sets the wave speed of the step
   limit. K is the bulk modulus of the elastic constants E and nu.
   A new EOS: a struct here with the members of tlsph_submodel.h, its read() in
   tlsph_eos.cpp, and its name in the EOS list at the end.
------------------------------------------------------------------------- */
#ifndef TLSPH_EOS_H
#define TLSPH_EOS_H

#include "tlsph_submodel.h"

#include <cmath>

namespace TLSPH {

class CoeffWords;

// what an EOS sees
struct EOSInput {
  double K;       // bulk modulus of E and nu
  double rho0;    // initial density
  double J;       // total volume ratio
  double e;       // specific internal energy above the initial state (plastic heating)
};

// p = -K ln J: the logarithmic (Hencky) volumetric law; MACHDYN's *EOS_LINEAR
struct EOSLog {
  static constexpr const char *name = "log";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(const EOSInput &in) const { return -in.K * std::log(in.J); }
  // -integral of -K ln J' dJ' from 1 to J (0.5 K ln^2 J would belong to a Kirchhoff
  // pressure -K ln J, i.e. a Cauchy pressure -K ln J / J)
  double energy(const EOSInput &in) const { return in.K * (in.J * std::log(in.J) - in.J + 1.0); }
  double bulk(const EOSInput &in) const { return in.K; }
};

// p = K (1 - J)
struct EOSLinear {
  static constexpr const char *name = "linear";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(const EOSInput &in) const { return in.K * (1.0 - in.J); }
  double energy(const EOSInput &in) const { return 0.5 * in.K * (1.0 - in.J) * (1.0 - in.J); }
  double bulk(const EOSInput &in) const { return in.K; }
};

// p = c0 + c1 mu + c2 mu^2 + c3 mu^3 with mu = 1/J - 1 = rho/rho0 - 1, the c2 term in
// compression (mu > 0) only: MACHDYN's *EOS_POLYNOMIAL without its internal-energy terms
// (which MACHDYN does not evaluate either)
struct EOSPolynomial {
  static constexpr const char *name = "polynomial";
  double c0 = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0;
  template <class V> void each_coefficient(V &&v)
  {
    v("eos_poly_c0", c0), v("eos_poly_c1", c1), v("eos_poly_c2", c2), v("eos_poly_c3", c3);
  }
  void read(CoeffWords &w);
  double pressure(const EOSInput &in) const
  {
    const double mu = 1.0 / in.J - 1.0;
    return c0 + mu * (c1 + mu * ((mu > 0.0 ? c2 : 0.0) + mu * c3));
  }
  // -integral from 1 to J of p dJ', with the integrals of mu^n dJ' in closed form
  double energy(const EOSInput &in) const
  {
    const double J = in.J;
    const double lj = std::log(J), a = 1.0 - 1.0 / J, b = 0.5 * (1.0 - 1.0 / (J * J));
    const double i1 = lj - (J - 1.0);
    const double i2 = a - 2.0 * lj + (J - 1.0);
    const double i3 = b - 3.0 * a + 3.0 * lj - (J - 1.0);
    return -(c0 * (J - 1.0) + c1 * i1 + (J < 1.0 ? c2 * i2 : 0.0) + c3 * i3);
  }
  double bulk(const EOSInput &) const { return c1; }
};

// no pressure: the deviatoric stress only (MACHDYN's *EOS_NONE); the wave speed of the step
// limit is then the shear modulus's, sqrt(4 G / (3 rho0))
struct EOSNone {
  static constexpr const char *name = "none";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(const EOSInput &) const { return 0.0; }
  double energy(const EOSInput &) const { return 0.0; }
  double bulk(const EOSInput &) const { return 0.0; }
};

// Mie-Grueneisen with the linear shock Hugoniot U_s = c0 + s u_p as its reference curve
// (MACHDYN's *EOS_SHOCK c0 S Gamma): p = p_H(eta) + Gamma rho e, eta = 1 - J,
// p_H = rho0 c0^2 eta / (1 - s eta)^2, rho = rho0 / J; e the specific internal energy that
// plastic heating added (pair_coeff heating; 0 without, and then p is the Hugoniot's).
// W is the Hugoniot part's, rho0 c0^2 / s^2 (1 / (1 - s eta) - 1 + ln(1 - s eta)).
struct EOSShock {
  static constexpr const char *name = "shock";
  double c0 = 0.0, s = 0.0, gamma = 0.0;
  template <class V> void each_coefficient(V &&v)
  {
    v("eos_shock_c0", c0), v("eos_shock_s", s), v("eos_shock_gamma", gamma);
  }
  void read(CoeffWords &w);
  double pressure(const EOSInput &in) const
  {
    const double eta = 1.0 - in.J, d = 1.0 - s * eta;
    return in.rho0 * c0 * c0 * eta / (d * d) + gamma * in.rho0 / in.J * in.e;
  }
  double energy(const EOSInput &in) const
  {
    const double eta = 1.0 - in.J, x = s * eta, k = in.rho0 * c0 * c0;
    if (std::abs(x) < 1.0e-4)    // the series, where the closed form cancels
      return k * eta * eta * (0.5 + x * (2.0 / 3.0 + 0.75 * x));
    return k / (s * s) * (1.0 / (1.0 - x) - 1.0 + std::log(1.0 - x));
  }
  double bulk(const EOSInput &in) const { return in.rho0 * c0 * c0; }
};

using EOS = Choice<EOSLog, EOSLinear, EOSPolynomial, EOSNone, EOSShock>;

}    // namespace TLSPH
#endif
