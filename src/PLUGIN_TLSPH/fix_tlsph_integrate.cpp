/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/integrate
   Velocity Verlet (Algorithm 1): half kick, drift, forces, half kick. It integrates only
   its group, so stock fixes (fix move, fix setforce, velocity set) can drive subgroups.
   With "cfl S" the step is S times the smallest particle limit l0/(c0 + |v|) over all
   ranks, set at the end of every step for the next one.
------------------------------------------------------------------------- */

#include "fix_tlsph_integrate.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "output.h"
#include "pair_tlsph.h"
#include "update.h"
#include "utils.h"

#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixTLSPHIntegrate::FixTLSPHIntegrate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), cfl(0.0), dtmax(0.0), pair(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix tlsph/integrate", error);
    if (strcmp(arg[iarg], "cfl") == 0) {
      cfl = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cfl <= 0.0 || cfl > 1.0)
        error->all(FLERR, "Fix tlsph/integrate cfl must be in (0, 1], got {}", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "dtmax") == 0) {
      dtmax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (dtmax <= 0.0)
        error->all(FLERR, "Fix tlsph/integrate dtmax must be > 0, got {}", arg[iarg + 1]);
    } else
      error->all(FLERR, "Unknown fix tlsph/integrate keyword '{}'; expected cfl or dtmax",
                 arg[iarg]);
    iarg += 2;
  }
  time_integrate = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 0;
}

int FixTLSPHIntegrate::setmask()
{
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE;
  if (cfl > 0.0) mask |= END_OF_STEP;
  return mask;
}

void FixTLSPHIntegrate::init()
{
  pair = dynamic_cast<PairTLSPH *>(force->pair_match("^tlsph$", 0));
  if (cfl > 0.0 && !pair) error->all(FLERR, "Fix tlsph/integrate cfl requires pair_style tlsph");
  reset_dt();
}

void FixTLSPHIntegrate::setup(int /*vflag*/)
{
  if (cfl > 0.0) adapt_dt();
}

void FixTLSPHIntegrate::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixTLSPHIntegrate::initial_integrate(int /*vflag*/)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    for (int k = 0; k < 3; k++) {
      v[i][k] += dtfm * f[i][k];
      x[i][k] += dtv * v[i][k];
    }
  }
}

void FixTLSPHIntegrate::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type, *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    for (int k = 0; k < 3; k++) v[i][k] += dtfm * f[i][k];
  }
}

void FixTLSPHIntegrate::end_of_step()
{
  adapt_dt();
}

// next step = cfl x global minimum particle limit, as fix dt/reset does it
void FixTLSPHIntegrate::adapt_dt()
{
  double dtloc = pair->stable_dt(), dtall;
  MPI_Allreduce(&dtloc, &dtall, 1, MPI_DOUBLE, MPI_MIN, world);
  double dt = cfl * dtall;
  if (dtmax > 0.0) dt = std::min(dt, dtmax);
  if (!(dt > 0.0) || dt >= 1.0e299) return;    // no TLSPH particles yet
  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}

// 1 = current time step, 2 = elapsed simulated time
double FixTLSPHIntegrate::compute_vector(int n)
{
  if (n == 0) return update->dt;
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}
