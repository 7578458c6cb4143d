/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/integrate
   Velocity Verlet of Algorithm 1 with an optional CFL-adaptive, MPI-global time step.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_INTEGRATE_H
#define LMP_FIX_TLSPH_INTEGRATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTLSPHIntegrate : public Fix {
 public:
  FixTLSPHIntegrate(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void end_of_step() override;
  void reset_dt() override;
  double compute_vector(int) override;

 private:
  double cfl, dtmax, dtv, dtf;
  class PairTLSPH *pair;
  void adapt_dt();
};

}    // namespace LAMMPS_NS

#endif
