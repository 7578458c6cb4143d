/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/damage
   Broken bonds / (broken + active bonds) of each particle: 0 intact, 1 fully separated.
   Broken bonds are kept across reference resets, so damage never heals.
------------------------------------------------------------------------- */

#include "compute_tlsph_damage.h"

#include "fix_tlsph_state.h"

using namespace LAMMPS_NS;

void ComputeTLSPHDamage::fill(int i, double *row)
{
  const double nb = state->state[i][FixTLSPHState::NBROKEN];
  row[0] = nb / (nb + state->npartner[i]);
}
