/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/defgrad (deformation gradient and det F)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_DEFGRAD_H
#define LMP_COMPUTE_TLSPH_DEFGRAD_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHDefgrad : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHDefgrad(class LAMMPS *lmp, int narg, char **arg) :
      ComputeTLSPHAtom(lmp, narg, arg, 10, {"total"}) {}

 protected:
  void fill(int i, double *row) override;
};

}    // namespace LAMMPS_NS

#endif
