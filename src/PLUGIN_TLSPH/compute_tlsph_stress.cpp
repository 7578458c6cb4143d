/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/stress
   Columns: sigma xx yy zz xy xz yz, von Mises stress, pressure (compression positive).
------------------------------------------------------------------------- */

#include "compute_tlsph_stress.h"

#include "pair_tlsph.h"

using namespace LAMMPS_NS;
using namespace TLSPH;

void ComputeTLSPHStress::fill(int i, double *row)
{
  const Mat3 sigma = pair->cauchy_stress(i, defgrad(i));    // no 'total': since the reset
  sym_to6(sigma, row);
  row[6] = von_mises(sigma);
  row[7] = -sigma.trace() / 3.0;
}
