/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/stress (Cauchy stress, von Mises stress, pressure)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_STRESS_H
#define LMP_COMPUTE_TLSPH_STRESS_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHStress : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHStress(class LAMMPS *lmp, int narg, char **arg) :
      ComputeTLSPHAtom(lmp, narg, arg, 8) {}

 protected:
  void fill(int i, double *row) override;
};

}    // namespace LAMMPS_NS

#endif
