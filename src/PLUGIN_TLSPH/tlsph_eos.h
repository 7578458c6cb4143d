/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: EOS sub-models of pair tlsph (pair_coeff ... eos NAME ...).
   Each gives the pressure p(J) (compression positive) from the total volume ratio J to
   the initial configuration, so volume never drifts during plastic flow, and the stored
   volumetric energy W(J) per initial volume with p = -dW/dJ, W(1) = 0. bulk(K) is the
   stiffness dp/d(1 - J) at J = 1, which sets the wave speed of the step limit; K is the
   bulk modulus of the elastic constants E and nu.
   A new EOS: a struct here with the members of tlsph_submodel.h, its read() in
   tlsph_eos.cpp, and its name in the EOS list at the end.
------------------------------------------------------------------------- */
#ifndef TLSPH_EOS_H
#define TLSPH_EOS_H

#include "tlsph_submodel.h"

#include <cmath>

namespace TLSPH {

class CoeffWords;

// p = -K ln J: the logarithmic (Hencky) volumetric law; MACHDYN's *EOS_LINEAR
struct EOSLog {
  static constexpr const char *name = "log";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(double K, double J) const { return -K * std::log(J); }
  // -integral of -K ln J' dJ' from 1 to J (0.5 K ln^2 J would belong to a Kirchhoff
  // pressure -K ln J, i.e. a Cauchy pressure -K ln J / J)
  double energy(double K, double J) const { return K * (J * std::log(J) - J + 1.0); }
  double bulk(double K) const { return K; }
};

// p = K (1 - J)
struct EOSLinear {
  static constexpr const char *name = "linear";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(double K, double J) const { return K * (1.0 - J); }
  double energy(double K, double J) const { return 0.5 * K * (1.0 - J) * (1.0 - J); }
  double bulk(double K) const { return K; }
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
  double pressure(double, double J) const
  {
    const double mu = 1.0 / J - 1.0;
    return c0 + mu * (c1 + mu * ((mu > 0.0 ? c2 : 0.0) + mu * c3));
  }
  // -integral from 1 to J of p dJ', with the integrals of mu^n dJ' in closed form
  double energy(double, double J) const
  {
    const double lj = std::log(J), a = 1.0 - 1.0 / J, b = 0.5 * (1.0 - 1.0 / (J * J));
    const double i1 = lj - (J - 1.0);
    const double i2 = a - 2.0 * lj + (J - 1.0);
    const double i3 = b - 3.0 * a + 3.0 * lj - (J - 1.0);
    return -(c0 * (J - 1.0) + c1 * i1 + (J < 1.0 ? c2 * i2 : 0.0) + c3 * i3);
  }
  double bulk(double) const { return c1; }
};

// no pressure: the deviatoric stress only (MACHDYN's *EOS_NONE); the wave speed of the step
// limit is then the shear modulus's, sqrt(4 G / (3 rho0))
struct EOSNone {
  static constexpr const char *name = "none";
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double pressure(double, double) const { return 0.0; }
  double energy(double, double) const { return 0.0; }
  double bulk(double) const { return 0.0; }
};

using EOS = Choice<EOSLog, EOSLinear, EOSPolynomial, EOSNone>;

}    // namespace TLSPH
#endif
