/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/damage (fraction of broken bonds per particle)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_DAMAGE_H
#define LMP_COMPUTE_TLSPH_DAMAGE_H

#include "compute_tlsph_atom.h"

namespace LAMMPS_NS {

class ComputeTLSPHDamage : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHDamage(class LAMMPS *lmp, int narg, char **arg) :
      ComputeTLSPHAtom(lmp, narg, arg, 1) {}

 protected:
  void fill(int i, double *row) override;
  bool reads_fields() const override { return false; }    // bond counts only
};

}    // namespace LAMMPS_NS

#endif
