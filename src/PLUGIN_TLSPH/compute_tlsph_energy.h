/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/energy (global energy balance terms)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_ENERGY_H
#define LMP_COMPUTE_TLSPH_ENERGY_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeTLSPHEnergy : public Compute {
 public:
  ComputeTLSPHEnergy(class LAMMPS *, int, char **);
  ~ComputeTLSPHEnergy() override;
  void init() override;
  void compute_vector() override;

 private:
  class PairTLSPH *pair;
};

}    // namespace LAMMPS_NS

#endif
