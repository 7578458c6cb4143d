/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/reset
   Displacement-triggered reference-configuration resets that keep stress and plastic
   history and compose the cumulative deformation gradient (Manson 2019, 4.1.1, App. A).
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_RESET_H
#define LMP_FIX_TLSPH_RESET_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixTLSPHReset : public Fix {
 public:
  FixTLSPHReset(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void post_force(int) override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  double up, length;
  bigint every;
  bool scope_all;
  int nbody;
  bigint nresets, last_step, last_count;
  class PairTLSPH *pair;
  class FixTLSPHState *state;
  void reset_bodies(const std::vector<int> &tripped);
};

}    // namespace LAMMPS_NS

#endif
