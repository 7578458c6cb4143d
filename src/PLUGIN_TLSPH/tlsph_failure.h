/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: failure sub-models of pair tlsph (pair_coeff ... failure KIND value ...,
   each kind at most once; several kinds may be combined).
   A particle criterion marks the particle failed (history column "failed") at the end of
   a step's stress update; from the next step on, every bond of a failed particle
   separates. The bond criterion (stretch) separates a single bond. Separated bonds stay
   broken across reference resets (fix tlsph/state keeps their partners' tags).
   A new kind: a struct here with the members of tlsph_submodel.h plus on(), and
   particle_fails() or bond_fails(), its read() in tlsph_failure.cpp, and its name in the
   Failure list at the end.
------------------------------------------------------------------------- */
#ifndef TLSPH_FAILURE_H
#define TLSPH_FAILURE_H

#include "tlsph_submodel.h"
#include "tlsph_tensor.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace TLSPH {

class CoeffWords;

// what a particle criterion sees at the end of the particle's stress update
struct FailureInput {
  double epsp, deps, epsdot;    // plastic strain, its increment this step, its rate
  const Mat3 &sigma;            // Cauchy stress
  const Mat3 &Ftot;             // deformation gradient from the initial configuration
  double &damage;               // the particle's damage history column
};

inline double largest_eigenvalue(const Mat3 &A)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[2];
}

// the particle fails once its equivalent plastic strain exceeds e (MACHDYN's
// *FAILURE_MAX_PLASTIC_STRAIN)
struct FailurePlasticStrain {
  static constexpr const char *name = "plastic_strain";
  static constexpr bool per_particle = true;
  double e = 0.0;
  template <class V> void each_coefficient(V &&v) { v("fail_plastic", e); }
  void read(CoeffWords &w);
  bool on() const { return e > 0.0; }
  bool particle_fails(const FailureInput &in) const { return in.epsp > e; }
};

// the particle fails once its largest principal Cauchy stress exceeds s (MACHDYN's
// *FAILURE_MAX_PRINCIPAL_STRESS, which MACHDYN parses but does not evaluate)
struct FailurePrincipalStress {
  static constexpr const char *name = "principal_stress";
  static constexpr bool per_particle = true;
  double s = 0.0;
  template <class V> void each_coefficient(V &&v) { v("fail_principal_stress", s); }
  void read(CoeffWords &w);
  bool on() const { return s > 0.0; }
  bool particle_fails(const FailureInput &in) const { return largest_eigenvalue(in.sigma) > s; }
};

// the particle fails once the largest principal value of its Green-Lagrange strain
// E = (F^T F - I)/2, F from the initial configuration (so resets do not reset it), exceeds
// e (MACHDYN's *FAILURE_MAX_PRINCIPAL_STRAIN, parsed but not evaluated there)
struct FailurePrincipalStrain {
  static constexpr const char *name = "principal_strain";
  static constexpr bool per_particle = true;
  double e = 0.0;
  template <class V> void each_coefficient(V &&v) { v("fail_principal_strain", e); }
  void read(CoeffWords &w);
  bool on() const { return e > 0.0; }
  bool particle_fails(const FailureInput &in) const
  {
    return 0.5 * (largest_eigenvalue(in.Ftot.transpose() * in.Ftot) - 1.0) > e;
  }
};

// Johnson-Cook damage: D += d(eps_p) / eps_f with the failure strain
// eps_f = (D1 + D2 exp(D3 sigma*)) (1 + D4 ln(epsdot / epsdot0)), sigma* = sigma_m /
// sigma_vm the stress triaxiality (positive in tension); the particle fails at D >= 1.
// The rate factor only above epsdot0, and eps_f at least 1e-6.
struct FailureJohnsonCook {
  static constexpr const char *name = "johnson_cook";
  static constexpr bool per_particle = true;
  double D1 = 0, D2 = 0, D3 = 0, D4 = 0, epsdot0 = 0;
  template <class V> void each_coefficient(V &&v)
  {
    v("fail_jc_D1", D1), v("fail_jc_D2", D2), v("fail_jc_D3", D3), v("fail_jc_D4", D4);
    v("fail_jc_epsdot0", epsdot0);
  }
  void read(CoeffWords &w);
  bool on() const { return epsdot0 > 0.0; }
  double failure_strain(const Mat3 &sigma, double epsdot) const
  {
    const double sm = sigma.trace() / 3.0;
    const double svm = std::sqrt(1.5 * deviator(sigma).squaredNorm());
    const double triax = svm > 0.0 ? sm / svm : 0.0;
    double ef = D1 + D2 * std::exp(D3 * triax);
    if (D4 != 0.0 && epsdot > epsdot0) ef *= 1.0 + D4 * std::log(epsdot / epsdot0);
    return std::max(ef, 1.0e-6);
  }
  bool particle_fails(const FailureInput &in) const
  {
    if (in.deps > 0.0) in.damage += in.deps / failure_strain(in.sigma, in.epsdot);
    return in.damage >= 1.0;
  }
};

// a bond separates when its stretch |x_ij| / |X_ij| - 1 exceeds s (MACHDYN's
// *FAILURE_MAX_PAIRWISE_STRAIN)
struct FailureStretch {
  static constexpr const char *name = "stretch";
  static constexpr bool per_particle = false;
  double s = 0.0;
  template <class V> void each_coefficient(V &&v) { v("fail_stretch", s); }
  void read(CoeffWords &w);
  bool on() const { return s > 0.0; }
  bool bond_fails(double r, double r0) const { return r > (1.0 + s) * r0; }
};

// the failure kinds of a type, each on or off
struct Failure : Set<FailurePlasticStrain, FailurePrincipalStress, FailurePrincipalStrain,
                     FailureJohnsonCook, FailureStretch> {
  // a particle criterion is on (its flag must reach the ghosts)
  bool particle() const
  {
    bool any = false;
    each_on([&](const auto &c) { any = any || std::decay_t<decltype(c)>::per_particle; });
    return any;
  }
  // every particle criterion that is on sees the input (Johnson-Cook's damage grows)
  bool particle_fails(const FailureInput &in) const
  {
    bool fails = false;
    each_on([&](const auto &c) {
      if constexpr (std::decay_t<decltype(c)>::per_particle) fails = c.particle_fails(in) || fails;
    });
    return fails;
  }
};

}    // namespace TLSPH
#endif
