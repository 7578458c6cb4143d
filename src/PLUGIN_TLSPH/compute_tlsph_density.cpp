/* ----------------------------------------------------------------------
   TLSPH plugin: compute tlsph/density
   Per-atom volume consistency: the SPH volume fraction of the current configuration,
     phi_i = sum_j V_j W(|x_j - x_i|, h_i)     (j over every TLSPH particle, i included),
   with the particles' current volumes V_j = V0_j det F_j and h_i = skr V_i^(1/dim) (so that
   a homogeneous compression leaves it unchanged), over the same sum in the initial
   configuration (stored when the partners were first built). A method whose volumes
   follow the motion keeps it at 1; particles that crowd together while det F does not see
   it (spurious compaction) read above 1, particles that drift apart below 1. Near free
   surfaces and dies the kernel is truncated, so the ratio is meaningful in the interior
   and where the surface was already a surface at the start. With affine: the ratio against
   the affinely moved neighbourhood instead (PairTLSPH::consistency_sums), carried over
   resets, which a distortion without crowding leaves at 1.
------------------------------------------------------------------------- */

#include "compute_tlsph_density.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "fix_tlsph_symmetry.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_tlsph.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using Col = FixTLSPHState::Column;

ComputeTLSPHDensity::ComputeTLSPHDensity(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), state(nullptr), list(nullptr), nmax(0),
    ratio(nullptr), volume(nullptr)
{
  if (narg == 4 && strcmp(arg[3], "affine") == 0)
    affine = true;
  else if (narg != 3)
    error->all(FLERR, "Compute tlsph/density: unknown argument '{}'; expected none or affine",
               arg[3]);
  peratom_flag = 1;
  size_peratom_cols = 0;
  comm_forward = 1;
}

ComputeTLSPHDensity::~ComputeTLSPHDensity()
{
  memory->destroy(ratio);
  memory->destroy(volume);
}

void ComputeTLSPHDensity::init()
{
  pair = PairTLSPH::find(lmp, "Compute tlsph/density");
  if (affine && (domain->xperiodic || domain->yperiodic || domain->zperiodic))
    error->all(FLERR, "Compute tlsph/density affine needs non-periodic boundaries (it compares "
                      "reference positions, which are unwrapped)");
  neighbor->add_request(this, NeighConst::REQ_FULL | NeighConst::REQ_OCCASIONAL);
}

void ComputeTLSPHDensity::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

void ComputeTLSPHDensity::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  state = pair->state;
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(ratio);
    memory->destroy(volume);
    memory->create(ratio, nmax, "tlsph/density:ratio");
    memory->create(volume, nmax, "tlsph/density:volume");
    vector_atom = ratio;
  }
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) ratio[i] = 0.0;
  if (!state || !state->built) return;
  double **st = state->state;
  const int *mask = atom->mask;
  const int sbit = state->groupbit;
  neighbor->build_one(list);
  if (affine) {    // the consistency ratio, carried over the resets
    state->forward_volume();
    pair->forward_reference();
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      TLSPH::Mat3 F;
      double phi, phi_aff;
      if ((mask[i] & groupbit) && (mask[i] & sbit) && state->npartner[i] > 0 &&
          pair->deformation(i, F) &&
          pair->consistency_sums(i, F, list->firstneigh[i], list->numneigh[i], phi, phi_aff, nullptr))
        ratio[i] = st[i][Col::CROWD] * phi / phi_aff;
    }
    return;
  }
  for (int i = 0; i < nlocal; i++) {    // current volumes V0 det F, ghosts included
    volume[i] = 0.0;
    if (!(mask[i] & sbit)) continue;
    TLSPH::Mat3 F;
    const bool have_F = state->npartner[i] > 0 && pair->deformation(i, F);
    volume[i] = st[i][Col::VOL0] * (have_F ? F.determinant() : 1.0);
  }
  tlsph_forward_comm(comm, state->mirror, this);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit) || !(mask[i] & sbit) || st[i][Col::PHI0] <= 0.0) continue;
    const double phi = pair->volume_fraction(i, list->firstneigh[i], list->numneigh[i], volume, 1);
    ratio[i] = phi / st[i][Col::PHI0];
  }
}

int ComputeTLSPHDensity::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = volume[list_[k]];
  return n;
}

void ComputeTLSPHDensity::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) volume[first + k] = buf[k];
}

double ComputeTLSPHDensity::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}
