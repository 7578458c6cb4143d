/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/ellipsoid (grain ellipsoid for OVITO)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_ELLIPSOID_H
#define LMP_COMPUTE_TLSPH_ELLIPSOID_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHEllipsoid : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHEllipsoid(class LAMMPS *lmp, int narg, char **arg) :
      ComputeTLSPHAtom(lmp, narg, arg, 7, {"total"}) {}

 protected:
  void fill(int i, double *row) override;
};

}    // namespace LAMMPS_NS

#endif
