/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/defgrad
   Columns: F xx xy xz yx yy yz zx zy zz (row-major, since the last reference build), det F.
------------------------------------------------------------------------- */

#include "compute_tlsph_defgrad.h"

#include "pair_tlsph.h"

using namespace LAMMPS_NS;
using namespace TLSPH;

void ComputeTLSPHDefgrad::fill(int i, double *row)
{
  const double *F = pair->defgrad[i];
  for (int k = 0; k < 9; k++) row[k] = F[k];
  row[9] = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(F).determinant();
}
