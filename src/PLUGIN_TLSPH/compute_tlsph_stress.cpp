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
  const double *s = pair->cauchy[i];
  for (int k = 0; k < 6; k++) row[k] = s[k];
  const Mat3 sigma = sym_from6(s);
  row[6] = von_mises(sigma);
  row[7] = -sigma.trace() / 3.0;
}
