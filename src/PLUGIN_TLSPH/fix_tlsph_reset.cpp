/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/reset
   After each force computation, a body whose pair separations changed by more than
   up x support radius (or an absolute length) since its reference was built gets a new
   reference configuration, the current one (Manson 2019, 4.1.1 and Appendix A):
     F_total <- F F_total       cumulative deformation, stored per particle
     s <- R s R^T               unrotated deviatoric stress re-expressed for R = I
     V_0 <- J V_0               reference volume; pressure stays a function of J V_0/V_init
     X <- x, partners rebuilt from the current neighbours within the body (topology change)
   Plastic strain and its rate are kept. The decision is one MPI-global reduction.
------------------------------------------------------------------------- */

#include "fix_tlsph_reset.h"

#include "atom.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "comm.h"
#include "force.h"
#include "modify.h"
#include "pair_tlsph.h"
#include "tlsph_args.h"
#include "update.h"
#include "utils.h"

#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace TLSPH;
using Col = FixTLSPHState::Column;

FixTLSPHReset::FixTLSPHReset(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), up(0.0), length(0.0), every(0), scope_all(false), nbody(1),
    nresets(0), last_step(-1), last_count(0), pair(nullptr), state(nullptr)
{
  KeywordSet given(lmp, "Fix tlsph/reset");
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix tlsph/reset", error);
    const std::string key = arg[iarg];
    given.once(key);
    if (key == "up") {
      up = arg_number(lmp, "fix tlsph/reset", key, arg[iarg + 1]);
      if (up <= 0.0) error->all(FLERR, "Fix tlsph/reset up must be > 0, got {}", arg[iarg + 1]);
    } else if (key == "length") {
      length = arg_number(lmp, "fix tlsph/reset", key, arg[iarg + 1]);
      if (length <= 0.0)
        error->all(FLERR, "Fix tlsph/reset length must be > 0, got {}", arg[iarg + 1]);
    } else if (key == "every") {
      every = arg_integer(lmp, "fix tlsph/reset", key, arg[iarg + 1]);
      if (every <= 0) error->all(FLERR, "Fix tlsph/reset every must be > 0, got {}", arg[iarg + 1]);
    } else if (key == "scope") {
      if (strcmp(arg[iarg + 1], "all") == 0) scope_all = true;
      else if (strcmp(arg[iarg + 1], "body") == 0) scope_all = false;
      else error->all(FLERR, "Fix tlsph/reset scope '{}' unknown; expected body or all", arg[iarg + 1]);
    } else
      error->all(FLERR, "Unknown fix tlsph/reset keyword '{}'; expected up, length, every or scope",
                 key);
  }
  if (up > 0.0 && length > 0.0)
    error->all(FLERR, "Fix tlsph/reset: give either up or length as the trigger, not both");
  if (up == 0.0 && length == 0.0 && every == 0)
    error->all(FLERR, "Fix tlsph/reset needs a trigger: up, length or every");
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
}

int FixTLSPHReset::setmask()
{
  return POST_FORCE;
}

void FixTLSPHReset::init()
{
  pair = PairTLSPH::find(lmp, "Fix tlsph/reset");
  auto fixes = modify->get_fix_by_style("^tlsph/state$");
  if (fixes.size() != 1) error->all(FLERR, "Fix tlsph/reset requires fix tlsph/state");
  state = dynamic_cast<FixTLSPHState *>(fixes[0]);
  if (modify->get_fix_by_style("^tlsph/reset$").size() > 1)
    error->all(FLERR, "Only one fix tlsph/reset may be defined");
  pair->set_reset_trigger(up, length);
  // bodies: molecule IDs when the atom style has them, else the whole TLSPH group
  int maxbody = 0;
  if (pair->molecule_bodies())
    for (int i = 0; i < atom->nlocal; i++) maxbody = std::max(maxbody, pair->body_of(i));
  MPI_Allreduce(&maxbody, &nbody, 1, MPI_INT, MPI_MAX, world);
  nbody += 1;
}

void FixTLSPHReset::post_force(int /*vflag*/)
{
  std::vector<int> trip(nbody, 0), tripall(nbody, 0);
  const bool forced = every > 0 && update->ntimestep % every == 0;
  const bool measured = up > 0.0 || length > 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || !(atom->mask[i] & state->groupbit)) continue;
    if (forced || (measured && pair->trip_ratio(i) > 1.0)) trip[scope_all ? 0 : pair->body_of(i)] = 1;
  }
  MPI_Allreduce(trip.data(), tripall.data(), nbody, MPI_INT, MPI_MAX, world);
  for (int b = 0; b < nbody; b++)
    if (tripall[b]) {
      reset_bodies(tripall);
      return;
    }
}

void FixTLSPHReset::reset_bodies(const std::vector<int> &tripped)
{
  const int nlocal = atom->nlocal;
  double **st = state->state;
  std::vector<char> only(atom->nmax, 0);
  bigint count = 0, lost = 0;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || !(atom->mask[i] & state->groupbit)) continue;
    if (!tripped[scope_all ? 0 : pair->body_of(i)]) continue;
    only[i] = 1;
    count++;
    Mat3 F, R, U;
    if (state->npartner[i] == 0) continue;
    if (!pair->deformation(i, F) || !polar_decomposition(F, R, U)) {
      // an inverted particle restarts from where it is, with its history; the deformation
      // since the last reset is lost from its cumulative F, which is flagged
      lost++;
      st[i][Col::FTOT_LOST] = 1.0;
      continue;
    }
    mat_to9(F * mat_from9(&st[i][Col::FTOT]), &st[i][Col::FTOT]);
    sym_to6(F * sym_from6(&st[i][Col::SHAPE]) * F.transpose(), &st[i][Col::SHAPE]);
    sym_to6(R * sym_from6(&st[i][Col::SDEV]) * R.transpose(), &st[i][Col::SDEV]);
    st[i][Col::VOL0] *= F.determinant();
    st[i][Col::NRESET] += 1.0;
  }
  pair->build_partners(&only);
  const bigint loc[2] = {count, lost};
  bigint all[2];
  MPI_Allreduce(loc, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  last_count = all[0];
  const bigint lost_all = all[1];
  if (lost_all > 0 && comm->me == 0)
    error->warning(FLERR,
                   "Fix tlsph/reset step {}: {} particles with a non-invertible F (det F <= 0) "
                   "at this reset: their cumulative F (and so compute tlsph/strain total) no "
                   "longer holds the deformation since the previous reset; compute "
                   "tlsph/history ftot_lost marks them",
                   update->ntimestep, lost_all);
  nresets++;
  last_step = update->ntimestep;
}

// 1 number of resets so far, 2 step of the last one (-1: none), 3 particles in it
double FixTLSPHReset::compute_vector(int n)
{
  if (n == 0) return nresets;
  if (n == 1) return last_step;
  return last_count;
}

void FixTLSPHReset::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    double list[3] = {(double) nresets, (double) last_step, (double) last_count};
    int size = 3 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
  }
}

void FixTLSPHReset::restart(char *buf)
{
  auto *list = (double *) buf;
  nresets = (bigint) list[0];
  last_step = (bigint) list[1];
  last_count = (bigint) list[2];
}
