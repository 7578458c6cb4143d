/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/integrate
   Velocity Verlet (Algorithm 1): half kick, drift, forces, half kick. It integrates only
   its group, so stock fixes (fix move, fix setforce, velocity set) can drive subgroups.
   With "cfl S" the step is S times the smallest particle limit l/(c0 + |v|) over all
   ranks (l: the particle's spacing l0 times its stretch sqrt(3 / tr C^-1), pair tlsph),
   and never above the explicit limit of the velocity-damping forces (viscosity,
   viscous hourglass; pair tlsph's damping_dt), set at the end of every step for the next.
   A restart file written during a run also holds each atom's force of that step and the
   CFL limit: forces that depend on velocity were evaluated with v(n+1/2) in the step, so
   recomputing them in the continued run's setup (with v(n+1)) would change its first
   step. The first step after read_restart kicks with the stored forces instead.
------------------------------------------------------------------------- */

#include "fix_tlsph_integrate.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "pair_tlsph.h"
#include "tlsph_args.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int RESTART_VERSION = 1;    // layout of the global and per-atom records
static constexpr int NREC = 4;               // per-atom record: length, f (3)

FixTLSPHIntegrate::FixTLSPHIntegrate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), cfl(0.0), dtmax(0.0), dtlimit(0.0), dtlimit_read(0.0),
    damping_sets_dt(false),
    frestart(nullptr), nmax(atom->nmax), pair(nullptr)
{
  TLSPH::KeywordSet given(lmp, "Fix tlsph/integrate");
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix tlsph/integrate", error);
    given.once(arg[iarg]);
    if (strcmp(arg[iarg], "cfl") == 0) {
      cfl = TLSPH::arg_number(lmp, "fix tlsph/integrate", "cfl", arg[iarg + 1]);
      if (cfl <= 0.0 || cfl > 1.0)
        error->all(FLERR, "Fix tlsph/integrate cfl must be in (0, 1], got {}", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "dtmax") == 0) {
      dtmax = TLSPH::arg_number(lmp, "fix tlsph/integrate", "dtmax", arg[iarg + 1]);
      if (dtmax <= 0.0)
        error->all(FLERR, "Fix tlsph/integrate dtmax must be > 0, got {}", arg[iarg + 1]);
    } else
      error->all(FLERR, "Unknown fix tlsph/integrate keyword '{}'; expected cfl or dtmax",
                 arg[iarg]);
    iarg += 2;
  }
  if (dtmax > 0.0 && cfl == 0.0)
    error->all(FLERR, "Fix tlsph/integrate dtmax caps the cfl step: give cfl too (without cfl "
                      "the step is LAMMPS's timestep)");
  time_integrate = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = NREC;
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixTLSPHIntegrate::~FixTLSPHIntegrate()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(frestart);
}

int FixTLSPHIntegrate::setmask()
{
  int mask = INITIAL_INTEGRATE | FINAL_INTEGRATE;
  if (cfl > 0.0) mask |= END_OF_STEP;
  return mask;
}

void FixTLSPHIntegrate::init()
{
  pair = PairTLSPH::find(lmp, cfl > 0.0 ? "Fix tlsph/integrate cfl" : nullptr);
  if (cfl > 0.0) pair->request_damping_dt();
  if (cfl == 0.0 && pair && pair->has_damping() && comm->me == 0 &&
      !modify->get_fix_by_style("^tlsph/reset$").empty())
    error->warning(FLERR, "Fix tlsph/integrate: fixed time step with fix tlsph/reset and "
                          "viscosity or hourglass control; after resets in compressed material "
                          "these forces stiffen beyond the step's damping limit, which only "
                          "'cfl' follows");
  reset_dt();
}

void FixTLSPHIntegrate::setup(int /*vflag*/)
{
  if (cfl > 0.0) adapt_dt(dtlimit_read);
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
  if (frestart) restore_forces();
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
  adapt_dt(0.0);
}

// next step = cfl x global minimum particle limit (measured now unless limit > 0),
// as fix dt/reset does it; the damping forces' own limit is not scaled by cfl
void FixTLSPHIntegrate::adapt_dt(double limit)
{
  if (!(limit > 0.0)) {
    const double loc[2] = {pair->stable_dt(), pair->damping_dt() / cfl};
    double glob[2];
    MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MIN, world);
    limit = std::min(glob[0], glob[1]);
    damping_sets_dt = glob[1] < glob[0];
  }
  dtlimit = limit;
  double dt = cfl * limit;
  if (dtmax > 0.0) dt = std::min(dt, dtmax);
  if (!(dt > 0.0) || dt >= 1.0e299) return;    // no TLSPH particles yet
  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}

// 1 = current time step, 2 = elapsed simulated time, 3 = 1 if the damping limit set it
double FixTLSPHIntegrate::compute_vector(int n)
{
  if (n == 0) return update->dt;
  if (n == 2) return damping_sets_dt ? 1.0 : 0.0;
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

/* ----------------------------------------------------------------------
   restart: global record = version, 1 if written during a run (then the per-atom records
   hold the step's forces), the CFL limit of the step; per-atom record = length, f
------------------------------------------------------------------------- */

// during a run atom->f holds the forces of the step just completed; outside one (command
// write_restart) atoms may have migrated since, and the next run recomputes its forces
bool FixTLSPHIntegrate::in_run() const
{
  return update->whichflag == 1;
}

void FixTLSPHIntegrate::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const bool run = in_run();
  double list[3] = {(double) RESTART_VERSION, run ? 1.0 : 0.0, run ? dtlimit : 0.0};
  int size = 3 * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 3, fp);
}

void FixTLSPHIntegrate::restart(char *buf)
{
  auto *list = (double *) buf;
  const int version = static_cast<int>(list[0]);
  if (version != RESTART_VERSION)
    error->all(FLERR,
               "Fix tlsph/integrate: restart file holds record version {}, this plugin reads "
               "version {}; rerun from the input with this plugin version",
               version, RESTART_VERSION);
  if (list[1] == 0.0) return;
  dtlimit_read = list[2];
  memory->create(frestart, nmax, NREC, "tlsph/integrate:frestart");
  for (int i = 0; i < nmax; i++) frestart[i][0] = 0.0;
}

int FixTLSPHIntegrate::pack_restart(int i, double *buf)
{
  if (!in_run()) {
    buf[0] = 1;
    return 1;
  }
  buf[0] = NREC;
  for (int k = 0; k < 3; k++) buf[1 + k] = atom->f[i][k];
  return NREC;
}

void FixTLSPHIntegrate::unpack_restart(int nlocal, int nth)
{
  if (!frestart) return;
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  if (static_cast<int>(extra[nlocal][m]) != NREC) return;
  frestart[nlocal][0] = 1.0;
  for (int k = 0; k < 3; k++) frestart[nlocal][1 + k] = extra[nlocal][m + 1 + k];
}

int FixTLSPHIntegrate::size_restart(int /*nlocal*/)
{
  return in_run() ? NREC : 1;
}

int FixTLSPHIntegrate::maxsize_restart()
{
  return NREC;
}

// the first step after read_restart kicks its group with the stored forces
void FixTLSPHIntegrate::restore_forces()
{
  double **f = atom->f;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && frestart[i][0] > 0.0)
      for (int k = 0; k < 3; k++) f[i][k] = frestart[i][1 + k];
  memory->destroy(frestart);
  dtlimit_read = 0.0;
}

/* ----------------------------------------------------------------------
   the stored forces move with their atoms until they are used; nothing otherwise
------------------------------------------------------------------------- */

void FixTLSPHIntegrate::grow_arrays(int nmax_new)
{
  nmax = nmax_new;
  if (frestart) memory->grow(frestart, nmax, NREC, "tlsph/integrate:frestart");
}

void FixTLSPHIntegrate::copy_arrays(int i, int j, int /*delflag*/)
{
  if (frestart) memcpy(frestart[j], frestart[i], NREC * sizeof(double));
}

// an atom created after read_restart gets the force its first setup computes
void FixTLSPHIntegrate::set_arrays(int i)
{
  if (frestart) frestart[i][0] = 0.0;
}

int FixTLSPHIntegrate::pack_exchange(int i, double *buf)
{
  if (!frestart) return 0;
  memcpy(buf, frestart[i], NREC * sizeof(double));
  return NREC;
}

int FixTLSPHIntegrate::unpack_exchange(int nlocal, double *buf)
{
  if (!frestart) return 0;
  memcpy(frestart[nlocal], buf, NREC * sizeof(double));
  return NREC;
}

double FixTLSPHIntegrate::memory_usage()
{
  return frestart ? (double) nmax * NREC * sizeof(double) : 0.0;
}
