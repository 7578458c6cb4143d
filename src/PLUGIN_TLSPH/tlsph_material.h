/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: material sub-models of pair tlsph, one small unit each.
   EOS: pressure from the total volume ratio J (so volume never drifts during plastic flow).
   Strength: deviatoric stress update in the unrotated frame with radial return.
   Section and equation numbers refer to Manson (2019), "Modelling closed-die forging
   operations using TLSPH".
------------------------------------------------------------------------- */
#ifndef TLSPH_MATERIAL_H
#define TLSPH_MATERIAL_H

#include "tlsph_flow_table.h"
#include "tlsph_tensor.h"

#include <cmath>
#include <memory>

namespace TLSPH {

enum class EOSKind { LOG, LINEAR };
enum class StrengthKind { ELASTIC, J2, JOHNSON_COOK, TABLE };

struct Material {
  // common (paper Table 1 names)
  double rho0 = 0.0, E = 0.0, nu = 0.0, skr = 2.01;
  EOSKind eos = EOSKind::LOG;
  // strength: J2 with linear hardening (sigma_y, H), Johnson-Cook, or a flow stress table
  StrengthKind strength = StrengthKind::ELASTIC;
  double sigma_y = 0.0, H = 0.0;
  double jc_A = 0, jc_B = 0, jc_n = 1, jc_C = 0, jc_epsdot0 = 1, jc_T0 = 0, jc_Tmelt = 1, jc_m = 1;
  std::shared_ptr<const FlowTable> table;    // strength table (restart: its own section)
  // temperature: initial value, plastic heating dT = beta sigma_y d(eps_p) / (rho cp)
  double T_init = 0.0, heat_beta = 0.0, heat_cp = 0.0;
  bool T_given = false;
  // material separation: a bond breaks when either particle's plastic strain exceeds
  // fail_plastic or the bond's stretch |x_ij|/|X_ij| - 1 exceeds fail_stretch (0 = off)
  double fail_plastic = 0.0, fail_stretch = 0.0;
  // effects (Eq. 13-14 and 16-18); visc_switch scales the viscosity by the volumetric share
  // of the rate of deformation (viscosity_switch), hg_elastic keeps the elastic hourglass
  // form (Eq. 18) in plastic flow instead of switching to the viscous one
  double q1 = 0.0, q2 = 0.0, Hg = 0.0;
  bool visc_switch = false, hg_elastic = false;
  // volume consistency: stiffness over K of the penalty on the SPH volume fraction's excess
  // over its initial value (PairTLSPH::consistency_forces; 0 = off)
  double consistency = 0.0;
  // derived
  double G = 0.0, K = 0.0, c0 = 0.0;
  bool set = false;

  // every coefficient with its name, the one list the restart file is written and read
  // by (by name: a file from a plugin with fewer coefficients reads with the defaults)
  template <class Visit> void each_coefficient(Visit &&v)
  {
    v("rho0", rho0), v("E", E), v("nu", nu), v("skr", skr), v("eos", eos);
    v("strength", strength), v("sigma_y", sigma_y), v("H", H);
    v("jc_A", jc_A), v("jc_B", jc_B), v("jc_n", jc_n), v("jc_C", jc_C);
    v("jc_epsdot0", jc_epsdot0), v("jc_T0", jc_T0), v("jc_Tmelt", jc_Tmelt), v("jc_m", jc_m);
    v("T_init", T_init), v("heat_beta", heat_beta), v("heat_cp", heat_cp), v("T_given", T_given);
    v("fail_plastic", fail_plastic), v("fail_stretch", fail_stretch);
    v("q1", q1), v("q2", q2), v("visc_switch", visc_switch), v("Hg", Hg), v("hg_elastic", hg_elastic);
    v("consistency", consistency);
    v("set", set);
  }

  void derive()
  {
    G = E / (2.0 * (1.0 + nu));                        // Eq. 20
    K = E / (3.0 * (1.0 - 2.0 * nu));
    c0 = std::sqrt((K + 4.0 * G / 3.0) / rho0);        // dilatational wave speed
  }
};

// Cauchy stress (Eq. 19) from the unrotated deviator s, the pressure p and the rotation R
// of F = R U
inline Mat3 cauchy_stress(const Mat3 &R, const Mat3 &s, double p)
{
  return R * (s - p * Mat3::Identity()) * R.transpose();
}

// pressure (compression positive) from the volume ratio to the initial configuration
inline double eos_pressure(const Material &m, double J)
{
  if (m.eos == EOSKind::LOG) return -m.K * std::log(J);
  return m.K * (1.0 - J);
}

// stored volumetric energy per initial volume, consistent with eos_pressure
inline double eos_energy(const Material &m, double J)
{
  if (m.eos == EOSKind::LOG) {
    const double lj = std::log(J);
    return 0.5 * m.K * lj * lj;
  }
  return 0.5 * m.K * (1.0 - J) * (1.0 - J);
}

// current yield stress for plastic strain epsp and rate epsdot
inline double yield_stress(const Material &m, double epsp, double epsdot, double T)
{
  if (m.strength == StrengthKind::J2) return m.sigma_y + m.H * epsp;    // Eq. 23 integrated
  if (m.strength == StrengthKind::TABLE) return m.table->stress(epsp, epsdot, T);
  // Johnson-Cook: (A + B eps^n)(1 + C ln(epsdot/epsdot0))(1 - T*^m)
  double y = m.jc_A + m.jc_B * std::pow(std::max(epsp, 0.0), m.jc_n);
  if (m.jc_C != 0.0 && epsdot > m.jc_epsdot0) y *= 1.0 + m.jc_C * std::log(epsdot / m.jc_epsdot0);
  if (T > m.jc_T0) {
    const double Ts = std::min((T - m.jc_T0) / (m.jc_Tmelt - m.jc_T0), 1.0);
    y *= 1.0 - std::pow(Ts, m.jc_m);
  }
  return y;
}

// hardening slope d sigma_y / d epsp used in the radial return denominator
inline double hardening_slope(const Material &m, double epsp, double epsdot, double T)
{
  if (m.strength == StrengthKind::J2) return m.H;
  if (m.strength == StrengthKind::TABLE) return m.table->slope(epsp, epsdot, T);
  if (m.jc_B == 0.0) return 0.0;
  const double e = std::max(epsp, 1.0e-8);
  return m.jc_B * m.jc_n * std::pow(e, m.jc_n - 1.0);
}

// Elastic trial and radial return (Eq. 21-25) on the unrotated deviatoric stress s.
// d is the unrotated rate of deformation (Eq. 11). Returns the plastic strain increment.
// The consistent denominator 3G + H is used (the paper's Algorithm 2 drops H).
inline double update_deviator(const Material &m, const Mat3 &d, double dt, Mat3 &s, double epsp,
                              double epsdot_old, double T)
{
  s += (2.0 * m.G * dt) * deviator(d);    // hypoelastic trial, unrotated frame
  if (m.strength == StrengthKind::ELASTIC) return 0.0;
  const double svm = std::sqrt(1.5 * s.squaredNorm());
  const double sy = yield_stress(m, epsp, epsdot_old, T);
  if (svm <= sy) return 0.0;
  // Eq. 21; a softening table's slope is kept above -2G so that the step stays a return
  const double H = std::max(hardening_slope(m, epsp, epsdot_old, T), -2.0 * m.G);
  const double deps = (svm - sy) / (3.0 * m.G + H);
  const double sy_new = yield_stress(m, epsp + deps, epsdot_old, T);           // Eq. 22-23
  s *= sy_new / svm;                                                           // Eq. 24-25
  return deps;
}

}    // namespace TLSPH
#endif
