/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/strain [green|log]
   Columns: xx yy zz xy xz yz of the Green-Lagrange strain (F^T F - I)/2 (default) or of
   the logarithmic (Hencky) strain ln(F^T F)/2, F since the last reference build.
------------------------------------------------------------------------- */

#include "compute_tlsph_strain.h"

#include "error.h"
#include "pair_tlsph.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace TLSPH;

static int nfixed(int narg, char **arg)
{
  return (narg > 3 && (strcmp(arg[3], "green") == 0 || strcmp(arg[3], "log") == 0)) ? 4 : 3;
}

ComputeTLSPHStrain::ComputeTLSPHStrain(LAMMPS *lmp, int narg, char **arg) :
    ComputeTLSPHAtom(lmp, narg, arg, 6, nfixed(narg, arg)),
    logarithmic(narg > 3 && strcmp(arg[3], "log") == 0)
{
}

void ComputeTLSPHStrain::fill(int i, double *row)
{
  const Mat3 F = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(pair->defgrad[i]);
  sym_to6(logarithmic ? log_strain(F) : green_lagrange(F), row);
}
