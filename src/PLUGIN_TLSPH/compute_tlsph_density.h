/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/density (volume consistency of the particles)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_DENSITY_H
#define LMP_COMPUTE_TLSPH_DENSITY_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeTLSPHDensity : public Compute {
 public:
  ComputeTLSPHDensity(class LAMMPS *, int, char **);
  ~ComputeTLSPHDensity() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void compute_peratom() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

 private:
  class PairTLSPH *pair;
  class FixTLSPHState *state;
  class NeighList *list;
  int nmax;
  double *ratio;     // output: volume fraction now over its value in the initial configuration
  double *volume;    // current particle volume V0 det F, local and ghost
  bool affine = false;    // output the consistency ratio against the affine neighbourhood
};

}    // namespace LAMMPS_NS

#endif
