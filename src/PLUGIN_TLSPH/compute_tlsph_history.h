/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: compute tlsph/history (fix tlsph/state's per-particle history by name)
------------------------------------------------------------------------- */

#ifndef LMP_COMPUTE_TLSPH_HISTORY_H
#define LMP_COMPUTE_TLSPH_HISTORY_H

#include "compute_tlsph_atom.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeTLSPHHistory : public ComputeTLSPHAtom {
 public:
  ComputeTLSPHHistory(class LAMMPS *, int, char **);

 protected:
  void fill(int i, double *row) override;
  bool reads_fields() const override { return false; }    // stored history only

 private:
  std::vector<int> cols;    // the state columns, in the order of the output
};

}    // namespace LAMMPS_NS

#endif
