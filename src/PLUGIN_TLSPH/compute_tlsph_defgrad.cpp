/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/defgrad
   Columns: F xx xy xz yx yy yz zx zy zz (row-major), det F; F since the last reference
   reset, or with keyword 'total' the cumulative F_total = F F_at_last_reset.
------------------------------------------------------------------------- */

#include "compute_tlsph_defgrad.h"

#include "pair_tlsph.h"

using namespace LAMMPS_NS;
using namespace TLSPH;

void ComputeTLSPHDefgrad::fill(int i, double *row)
{
  const Mat3 F = defgrad(i);
  mat_to9(F, row);
  row[9] = F.determinant();
}
