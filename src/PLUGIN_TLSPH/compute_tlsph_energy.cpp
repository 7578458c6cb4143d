/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/energy
   Global vector: 1 kinetic energy of the group, 2 stored elastic energy, 3 plastic work,
   4 viscous work, 5 hourglass work, 7 fracture work (the stored energy of the particles
   whose bonds broke, lost with the bonds); 3-5 and 7 accumulated since the pair was
   defined and carried across restart files by fix tlsph/state; 6 the sum of 1-5 and 7,
   which an energy balance compares with the external work (7 comes last so that the
   columns 1-6 keep their numbers).
------------------------------------------------------------------------- */

#include "compute_tlsph_energy.h"

#include "atom.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "force.h"
#include "memory.h"
#include "pair_tlsph.h"
#include "update.h"

#include <mpi.h>

using namespace LAMMPS_NS;

ComputeTLSPHEnergy::ComputeTLSPHEnergy(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr)
{
  if (narg != 3) error->all(FLERR, "Compute tlsph/energy takes no arguments");
  vector_flag = 1;
  size_vector = 7;
  extvector = 1;
  memory->create(vector, size_vector, "tlsph/energy:vector");
}

ComputeTLSPHEnergy::~ComputeTLSPHEnergy()
{
  memory->destroy(vector);
}

void ComputeTLSPHEnergy::init()
{
  pair = PairTLSPH::find(lmp, "Compute tlsph/energy");
  pair->request_tally();
}

void ComputeTLSPHEnergy::compute_vector()
{
  invoked_vector = update->ntimestep;
  double **v = atom->v;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const FixTLSPHState::Tally &t = pair->state->tally;
  double loc[6] = {0.0, t.elastic, t.plastic, t.viscous, t.hourglass, t.fracture};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[atom->type[i]];
    loc[0] += 0.5 * m * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
  }
  loc[0] *= force->mvv2e;
  double all[6];
  MPI_Allreduce(loc, all, 6, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < 5; k++) vector[k] = all[k];
  vector[6] = all[5];
  vector[5] = all[0] + all[1] + all[2] + all[3] + all[4] + all[5];
}
