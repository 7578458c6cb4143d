/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: strength sub-models of pair tlsph (pair_coeff ... strength NAME ...).
   Each plastic model gives the flow stress sigma_y(eps_p, eps_p-dot, T) the radial return
   (Eq. 21-25) returns to, and its slope d sigma_y / d eps_p; the elastic model has no
   yield. All share the history columns plastic strain, its rate and temperature.
   A new model: a struct here with the members of tlsph_submodel.h, its read() in
   tlsph_strength.cpp, and its name in the Strength list at the end.
------------------------------------------------------------------------- */
#ifndef TLSPH_STRENGTH_H
#define TLSPH_STRENGTH_H

#include "tlsph_flow_table.h"
#include "tlsph_submodel.h"
#include "tlsph_tensor.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace TLSPH {

class CoeffWords;

// no yield: hypoelastic deviator only
struct StrengthElastic {
  static constexpr const char *name = "elastic";
  static constexpr bool plastic = false;
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &) {}
  double initial_temperature() const { return 0.0; }
  double yield(double, double, double) const { return 0.0; }
  double slope(double, double, double) const { return 0.0; }
};

// J2 with linear hardening, sigma_y + H eps_p (Eq. 23 integrated)
struct StrengthJ2 {
  static constexpr const char *name = "j2";
  static constexpr bool plastic = true;
  double sigma_y = 0.0, H = 0.0;
  template <class V> void each_coefficient(V &&v) { v("sigma_y", sigma_y), v("H", H); }
  void read(CoeffWords &w);
  double initial_temperature() const { return 0.0; }
  double yield(double epsp, double, double) const { return sigma_y + H * epsp; }
  double slope(double, double, double) const { return H; }
};

// Johnson-Cook: (A + B eps^n)(1 + C ln(epsdot/epsdot0))(1 - T*^m)
struct StrengthJohnsonCook {
  static constexpr const char *name = "johnson_cook";
  static constexpr bool plastic = true;
  double A = 0, B = 0, n = 1, C = 0, epsdot0 = 1, T0 = 0, Tmelt = 1, m = 1;
  template <class V> void each_coefficient(V &&v)
  {
    v("jc_A", A), v("jc_B", B), v("jc_n", n), v("jc_C", C);
    v("jc_epsdot0", epsdot0), v("jc_T0", T0), v("jc_Tmelt", Tmelt), v("jc_m", m);
  }
  void read(CoeffWords &w);
  double initial_temperature() const { return T0; }
  double yield(double epsp, double epsdot, double T) const
  {
    double y = A + B * std::pow(std::max(epsp, 0.0), n);
    if (C != 0.0 && epsdot > epsdot0) y *= 1.0 + C * std::log(epsdot / epsdot0);
    if (T > T0) {
      const double Ts = std::min((T - T0) / (Tmelt - T0), 1.0);
      y *= 1.0 - std::pow(Ts, m);
    }
    return y;
  }
  double slope(double epsp, double, double) const
  {
    if (B == 0.0) return 0.0;
    return B * n * std::pow(std::max(epsp, 1.0e-8), n - 1.0);
  }
};

// a flow stress table sigma_y(eps_p, eps_p-dot, T) from a CSV file (tlsph_flow_table.h);
// the table is written to restart files in a section of its own
struct StrengthTable {
  static constexpr const char *name = "table";
  static constexpr bool plastic = true;
  std::shared_ptr<const FlowTable> table;
  std::string file;
  template <class V> void each_coefficient(V &&) {}
  void read(CoeffWords &w);
  double initial_temperature() const { return 0.0; }
  double yield(double epsp, double epsdot, double T) const { return table->stress(epsp, epsdot, T); }
  double slope(double epsp, double epsdot, double T) const { return table->slope(epsp, epsdot, T); }
};

using Strength = Choice<StrengthElastic, StrengthJ2, StrengthJohnsonCook, StrengthTable>;

// Elastic trial and radial return (Eq. 21-25) on the unrotated deviatoric stress s with
// shear modulus G; d is the unrotated rate of deformation (Eq. 11). Returns the plastic
// strain increment. The consistent denominator 3G + H is used (the paper's Algorithm 2
// drops H).
template <class Model>
double radial_return(const Model &model, double G, const Mat3 &d, double dt, Mat3 &s,
                     double epsp, double epsdot_old, double T)
{
  s += (2.0 * G * dt) * deviator(d);    // hypoelastic trial, unrotated frame
  if constexpr (!Model::plastic) return 0.0;
  const double svm = std::sqrt(1.5 * s.squaredNorm());
  const double sy = model.yield(epsp, epsdot_old, T);
  if (svm <= sy) return 0.0;
  // Eq. 21; a softening model's slope is kept above -2G so that the step stays a return
  const double H = std::max(model.slope(epsp, epsdot_old, T), -2.0 * G);
  const double deps = (svm - sy) / (3.0 * G + H);
  const double sy_new = model.yield(epsp + deps, epsdot_old, T);    // Eq. 22-23
  s *= sy_new / svm;                                                // Eq. 24-25
  return deps;
}

}    // namespace TLSPH
#endif
