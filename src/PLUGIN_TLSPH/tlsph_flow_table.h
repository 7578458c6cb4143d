/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: a tabulated flow stress sigma_y(eps_p, eps_p-dot, T), the form forging
   codes import from material databases. No LAMMPS dependency.

   CSV file: a header line naming the columns strain, flow_stress and optionally
   strain_rate and temperature (any order, case-insensitive); then one row per grid
   point, every combination of the axes' values exactly once (any row order); '#' starts
   a comment. Interpolation: linear in the plastic strain, linear in ln(strain rate),
   linear in temperature; outside an axis's range the value at its end (no
   extrapolation: beyond the last strain the flow stress stays constant).
------------------------------------------------------------------------- */
#ifndef TLSPH_FLOW_TABLE_H
#define TLSPH_FLOW_TABLE_H

#include <string>
#include <vector>

namespace TLSPH {

class FlowTable {
 public:
  // parse CSV text (name is used in messages); every problem is thrown as
  // std::runtime_error naming the file and the line
  static FlowTable parse_csv(const std::string &text, const std::string &name);
  static FlowTable read_csv(const std::string &path);

  double stress(double eps, double rate, double T) const;
  // d sigma_y / d eps_p at (rate, T): the slope of the strain interval eps lies in (0
  // outside the strain range)
  double slope(double eps, double rate, double T) const;

  // axis sizes and ranges, for the log
  int size(int axis) const { return (int) axis_[axis].size(); }
  double lowest(int axis) const { return axis_[axis].front(); }
  double highest(int axis) const { return axis_[axis].back(); }
  enum { STRAIN = 0, RATE = 1, TEMPERATURE = 2 };    // axis_[RATE] holds the rates' logs

  // flat form for restart files
  std::vector<double> pack() const;
  static FlowTable unpack(const double *data, std::size_t n);

 private:
  std::vector<double> axis_[3];
  std::vector<double> sigma_;    // sigma_[(it * nrate + ir) * nstrain + ie]
  double at(int ie, int ir, int it) const
  {
    return sigma_[((std::size_t) it * axis_[RATE].size() + ir) * axis_[STRAIN].size() + ie];
  }
};

}    // namespace TLSPH
#endif
