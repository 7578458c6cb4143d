/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/strain (strain since the last reference build)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_STRAIN_H
#define LMP_COMPUTE_TLSPH_STRAIN_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHStrain : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHStrain(class LAMMPS *, int, char **);

 protected:
  void fill(int i, double *row) override;
};

}    // namespace LAMMPS_NS

#endif
