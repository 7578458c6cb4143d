/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the material of one atom type of pair tlsph: its elastic constants, its
   EOS and strength models (tlsph_eos.h, tlsph_strength.h: pressure from the total volume
   ratio J, so volume never drifts during plastic flow; the deviatoric update in the
   unrotated frame with radial return), its failure kinds (tlsph_failure.h), heating and
   the numerical effects.
   Section and equation numbers refer to Manson (2019), "Modelling closed-die forging
   operations using TLSPH".
------------------------------------------------------------------------- */
#ifndef TLSPH_MATERIAL_H
#define TLSPH_MATERIAL_H

#include "tlsph_eos.h"
#include "tlsph_failure.h"
#include "tlsph_strength.h"
#include "tlsph_tensor.h"

#include <cmath>

namespace TLSPH {

class CoeffWords;

// plastic heating (Taylor-Quinney): a share beta of the plastic work heats the particle,
// dT = beta w_p / (rho cp) with w_p = sigma_y d(eps_p) per volume (pair_coeff heating)
struct Heating {
  double beta = 0.0, cp = 0.0;
  template <class V> void each_coefficient(V &&v) { v("heat_beta", beta), v("heat_cp", cp); }
  void read(CoeffWords &w);
  bool on() const { return beta > 0.0; }
  // the temperature rise of a particle of the given mass and current volume
  double rise(double wp, double volume, double mass) const { return beta * wp * volume / (mass * cp); }
};

struct Material {
  // common (paper Table 1 names)
  double rho0 = 0.0, E = 0.0, nu = 0.0, skr = 2.01;
  EOS eos;              // tlsph_eos.h (default log)
  Strength strength;    // tlsph_strength.h (default elastic)
  // temperature: initial value (given, or the strength model's), and plastic heating
  double T_init = 0.0;
  bool T_given = false;
  Heating heating;
  Failure failure;      // tlsph_failure.h (default none)
  // effects (Eq. 13-14 and 16-18); visc_switch scales the viscosity by the volumetric share
  // of the rate of deformation (viscosity_switch), hg_elastic keeps the elastic hourglass
  // form (Eq. 18) in plastic flow instead of switching to the viscous one
  double q1 = 0.0, q2 = 0.0, Hg = 0.0;
  bool visc_switch = false, hg_elastic = false;
  // volume consistency: stiffness over K of the penalty on the SPH volume fraction's excess
  // over that of its affinely moved neighbourhood (PairTLSPH::consistency_stress and
  // consistency_forces; 0 = off)
  double consistency = 0.0;
  // derived
  double G = 0.0, K = 0.0, c0 = 0.0;
  bool set = false;

  // every coefficient with its name, the one list the restart file is written and read
  // by (by name: a file from a plugin with fewer coefficients reads with the defaults)
  template <class Visit> void each_coefficient(Visit &&v)
  {
    v("rho0", rho0), v("E", E), v("nu", nu), v("skr", skr);
    v("eos", eos.kind), eos.each_coefficient(v);
    v("strength", strength.kind), strength.each_coefficient(v);
    v("T_init", T_init), heating.each_coefficient(v), v("T_given", T_given);
    failure.each_coefficient(v);
    v("q1", q1), v("q2", q2), v("visc_switch", visc_switch), v("Hg", Hg), v("hg_elastic", hg_elastic);
    v("consistency", consistency);
    v("set", set);
  }

  void derive()
  {
    G = E / (2.0 * (1.0 + nu));                        // Eq. 20
    K = E / (3.0 * (1.0 - 2.0 * nu));
    const EOSInput at_rest{K, rho0, 1.0, 0.0};
    const double Kv = eos.visit([&](const auto &e) { return e.bulk(at_rest); });
    c0 = std::sqrt((Kv + 4.0 * G / 3.0) / rho0);       // dilatational wave speed
  }
};

// Cauchy stress (Eq. 19) from the unrotated deviator s, the pressure p and the rotation R
// of F = R U
inline Mat3 cauchy_stress(const Mat3 &R, const Mat3 &s, double p)
{
  return R * (s - p * Mat3::Identity()) * R.transpose();
}

// pressure (compression positive) from the volume ratio J to the initial configuration and
// the specific internal energy e that plastic heating added
inline double eos_pressure(const Material &m, double J, double e)
{
  const EOSInput in{m.K, m.rho0, J, e};
  return m.eos.visit([&](const auto &model) { return model.pressure(in); });
}

// stored volumetric energy per initial volume, consistent with eos_pressure
inline double eos_energy(const Material &m, double J)
{
  const EOSInput in{m.K, m.rho0, J, 0.0};
  return m.eos.visit([&](const auto &model) { return model.energy(in); });
}

// the deviatoric update with the chosen strength model (Eq. 21-25, tlsph_strength.h);
// returns the plastic strain increment. Out of line: inlined into the stress stage, the
// models' returns cost more than the call (cachegrind on the bench block: +0.35 % of the
// run's instructions inlined, +0.07 % out of line, against the former enum switch)
[[gnu::noinline]] inline double update_deviator(const Material &m, const Mat3 &d, double dt, Mat3 &s, double epsp,
                              double epsdot_old, double T)
{
  return m.strength.visit(
      [&](const auto &model) { return radial_return(model, m.G, d, dt, s, epsp, epsdot_old, T); });
}

}    // namespace TLSPH
#endif
