/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/integrate
   Velocity Verlet of Algorithm 1 with an optional CFL-adaptive, MPI-global time step.
   Restart files written during a run hold the last step's forces and CFL limit, so a
   continued run takes its first step exactly as the uninterrupted run would.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_INTEGRATE_H
#define LMP_FIX_TLSPH_INTEGRATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixTLSPHIntegrate : public Fix {
 public:
  FixTLSPHIntegrate(class LAMMPS *, int, char **);
  ~FixTLSPHIntegrate() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void end_of_step() override;
  void reset_dt() override;
  double compute_vector(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 private:
  double cfl, dtmax, dtv, dtf;
  double dtlimit;         // global limit of the last step, dt = cfl x dtlimit (cfl only)
  double dtlimit_read;    // the limit read from a restart file for the next setup, 0: none
  bool damping_sets_dt;   // the damping forces' limit, not the CFL limit, set the last step
  // per atom, from a restart file until the first step uses it: 1 if set, then f (4);
  // nullptr otherwise, so a run that did not read a restart file carries nothing
  double **frestart;
  int nmax;
  class PairTLSPH *pair;
  void adapt_dt(double);
  void restore_forces();
  bool in_run() const;
};

}    // namespace LAMMPS_NS

#endif
