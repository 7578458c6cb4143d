/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/hgerror
   Kernel-weighted mean over partners of |F_i X_ij - x_ij| / |X_ij| (Eq. 16-17, one side):
   0 for any affine motion, large where neighbours move in a zero-energy pattern.
------------------------------------------------------------------------- */

#include "compute_tlsph_hgerror.h"

#include "pair_tlsph.h"

using namespace LAMMPS_NS;

void ComputeTLSPHHgerror::fill(int i, double *row)
{
  row[0] = pair->hourglass_error(i, defgrad(i));    // no 'total': since the reset
}
