/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/ellipsoid
   The sphere of diameter l0 (particle spacing) deformed by F: columns are the three
   diameters l0 x principal stretches of V = F R^T (OVITO "Aspherical Shape" with
   dump_modify colname shapex shapey shapez) and the orientation quaternion w i j k
   (OVITO "Orientation" with colname quatw quati quatj quatk). Keyword 'total': the
   cumulative F over all resets, so the grain shows the whole flow.
------------------------------------------------------------------------- */

#include "compute_tlsph_ellipsoid.h"

#include "domain.h"
#include "fix_tlsph_state.h"
#include "pair_tlsph.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace TLSPH;

void ComputeTLSPHEllipsoid::fill(int i, double *row)
{
  const Mat3 F = defgrad(i);
  const double vol = state->state[i][FixTLSPHState::VOL0];
  const double l0 = spacing(vol, domain->dimension);
  Vec3 stretch;
  Eigen::Quaterniond q;
  if (!stretch_ellipsoid(F, stretch, q)) return;
  for (int k = 0; k < 3; k++) row[k] = l0 * stretch[k];
  row[3] = q.w();
  row[4] = q.x();
  row[5] = q.y();
  row[6] = q.z();
}
