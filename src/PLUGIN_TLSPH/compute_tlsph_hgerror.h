/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/hgerror (hourglass error per particle)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_HGERROR_H
#define LMP_COMPUTE_TLSPH_HGERROR_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHHgerror : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHHgerror(class LAMMPS *lmp, int narg, char **arg) :
      ComputeTLSPHAtom(lmp, narg, arg, 1) {}

 protected:
  void fill(int i, double *row) override;
};

}    // namespace LAMMPS_NS

#endif
