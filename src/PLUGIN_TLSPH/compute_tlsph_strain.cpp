/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/strain [green|log] [total]
   Columns: xx yy zz xy xz yz of the Green-Lagrange strain (F^T F - I)/2 (default) or of
   the logarithmic (Hencky) strain ln(F^T F)/2, then the equivalent strain
   sqrt(2/3 e':e'). F since the last reference reset, or with 'total' the cumulative one.
------------------------------------------------------------------------- */

#include "compute_tlsph_strain.h"

#include "error.h"
#include "pair_tlsph.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace TLSPH;

ComputeTLSPHStrain::ComputeTLSPHStrain(LAMMPS *lmp, int narg, char **arg) :
    ComputeTLSPHAtom(lmp, narg, arg, 7, {"green", "log", "total"})
{
  if (has("green") && has("log"))
    error->all(FLERR, "Compute tlsph/strain: choose green or log, not both");
}

void ComputeTLSPHStrain::fill(int i, double *row)
{
  const Mat3 F = defgrad(i);
  const Mat3 e = has("log") ? log_strain(F) : green_lagrange(F);
  sym_to6(e, row);
  const Mat3 d = deviator(e);
  row[6] = std::sqrt(2.0 / 3.0 * d.squaredNorm());    // equivalent (von Mises) strain
}
