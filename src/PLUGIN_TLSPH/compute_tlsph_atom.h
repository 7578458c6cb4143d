/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: common base of the per-atom TLSPH computes. A derived compute names its
   columns and fills one row per particle from the pair's fields (F, stress, hourglass
   error), which the pair evaluates when the compute is invoked: a step stores none of them.
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_ATOM_H
#define LMP_COMPUTE_TLSPH_ATOM_H

#include "compute.h"
#include "tlsph_tensor.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeTLSPHAtom : public Compute {
 public:
  // keywords: the words this compute accepts after its style name (each at most once)
  ComputeTLSPHAtom(class LAMMPS *, int, char **, int ncols,
                   const std::vector<const char *> &keywords = {});
  ~ComputeTLSPHAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 protected:
  class PairTLSPH *pair;
  class FixTLSPHState *state;
  virtual void fill(int i, double *row) = 0;
  virtual bool reads_fields() const { return true; }    // fill needs F (active partners)
  bool has(const char *keyword) const;    // was the keyword given
  // deformation gradient of particle i: since the last reset, or with 'total' since the start
  TLSPH::Mat3 defgrad(int i) const;

 private:
  std::vector<std::string> given;
  int nmax;
  double **out;
  double *outvec;
};

}    // namespace LAMMPS_NS

#endif
