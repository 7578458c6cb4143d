/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: common base of the per-atom TLSPH computes. A derived compute names its
   columns and fills one row per particle from the pair's per-step outputs, which the pair
   stores only while at least one such compute exists.
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_ATOM_H
#define LMP_COMPUTE_TLSPH_ATOM_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeTLSPHAtom : public Compute {
 public:
  ComputeTLSPHAtom(class LAMMPS *, int, char **, int ncols, int first_keyword_arg);
  ~ComputeTLSPHAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 protected:
  class PairTLSPH *pair;
  class FixTLSPHState *state;
  virtual void fill(int i, double *row) = 0;

 private:
  int nmax;
  double **out;
  double *outvec;
};

}    // namespace LAMMPS_NS

#endif
