/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/state
   Owns every per-atom quantity of the TLSPH method that must survive a time step:
   the reference configuration, the stress and plastic history, and the reference
   partner lists with their constant (between resets) bond data in double precision.
   All of it moves with its atom across MPI ranks and is stored in restart files, with
   the energy tallies the pair adds into (plastic, viscous, hourglass, fracture work).
------------------------------------------------------------------------- */

#include "fix_tlsph_state.h"
#include "fix_tlsph_symmetry.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "tlsph_args.h"
#include "utils.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int RESTART_VERSION = 11;    // layout of the global and per-atom records

// every state column has exactly one name, the names in column order (a new column
// without a name does not compile)
static constexpr bool names_cover_columns()
{
  int next = 0;
  for (const FixTLSPHState::Named &n : FixTLSPHState::NAMED) {
    if (n.first != next || n.width < 1) return false;
    next += n.width;
  }
  return next == FixTLSPHState::NSTATE;
}
static_assert(names_cover_columns(), "FixTLSPHState::NAMED must name every column once, in order");
static constexpr int NGLOBAL = 8;            // global record: count, version, capacity, built,
                                             // work (plastic, viscous, hourglass, fracture)
static constexpr int NWORK = NGLOBAL - 4;

FixTLSPHState::FixTLSPHState(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), state(nullptr), npartner(nullptr), partner(nullptr), bond(nullptr),
    jlocal(nullptr), maxpartner(1), built(0), volume_given(0.0), mirror(nullptr), nmax(0)
{
  TLSPH::KeywordSet given(lmp, "Fix tlsph/state");
  int iarg = 3;
  while (iarg < narg) {
    given.once(arg[iarg]);
    if (strcmp(arg[iarg], "volume") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix tlsph/state volume", error);
      volume_given = TLSPH::arg_number(lmp, "fix tlsph/state", "volume", arg[iarg + 1]);
      if (volume_given <= 0.0)
        error->all(FLERR, "Fix tlsph/state volume must be > 0, got {}", arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix tlsph/state keyword '{}'; expected: volume", arg[iarg]);
  }

  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  peratom_flag = 1;
  size_peratom_cols = NSTATE;
  peratom_freq = 1;
  comm_forward = 1;

  FixTLSPHState::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  update_maxexchange();
}

FixTLSPHState::~FixTLSPHState()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state);
  memory->destroy(npartner);
  memory->destroy(partner);
  memory->destroy(bond);
  memory->destroy(jlocal);
}

int FixTLSPHState::setmask()
{
  return 0;
}

void FixTLSPHState::init()
{
  if (modify->get_fix_by_style("^tlsph/state$").size() > 1)
    error->all(FLERR, "Only one fix tlsph/state may be defined");
  mirror = FixTLSPHSymmetry::find(lmp);
}

tagint FixTLSPHState::key_of(int j) const
{
  return partner_key(atom->tag[j], mirror ? mirror->planes_of(j) : 0);
}

/* ---------------------------------------------------------------------- */

void FixTLSPHState::grow_arrays(int nmax_new)
{
  nmax = nmax_new;
  memory->grow(state, nmax, NSTATE, "tlsph/state:state");
  memory->grow(npartner, nmax, "tlsph/state:npartner");
  memory->grow(partner, nmax, maxpartner, "tlsph/state:partner");
  memory->grow(bond, nmax, maxpartner * NBOND, "tlsph/state:bond");
  memory->grow(jlocal, nmax, maxpartner, "tlsph/state:jlocal");
  array_atom = state;
}

void FixTLSPHState::set_maxpartner(int maxp)
{
  if (maxp < 1) maxp = 1;
  maxpartner = maxp;
  memory->destroy(partner);
  memory->destroy(bond);
  memory->destroy(jlocal);
  memory->create(partner, nmax, maxpartner, "tlsph/state:partner");
  memory->create(bond, nmax, maxpartner * NBOND, "tlsph/state:bond");
  memory->create(jlocal, nmax, maxpartner, "tlsph/state:jlocal");
  update_maxexchange();
}

void FixTLSPHState::grow_partners(int maxp)
{
  if (maxp <= maxpartner) return;
  tagint **p_new;
  double **b_new;
  memory->create(p_new, nmax, maxp, "tlsph/state:partner");
  memory->create(b_new, nmax, maxp * NBOND, "tlsph/state:bond");
  for (int i = 0; i < atom->nlocal; i++) {
    memcpy(p_new[i], partner[i], ntags(i) * sizeof(tagint));
    memcpy(b_new[i], bond[i], npartner[i] * NBOND * sizeof(double));
  }
  memory->destroy(partner);
  memory->destroy(bond);
  memory->destroy(jlocal);
  partner = p_new;
  bond = b_new;
  memory->create(jlocal, nmax, maxp, "tlsph/state:jlocal");
  maxpartner = maxp;
  update_maxexchange();
}

void FixTLSPHState::update_maxexchange()
{
  maxexchange = NSTATE + 1 + maxpartner * (1 + NBOND);
  maxexchange_dynamic = 1;
}

// a new atom: its reference configuration is where it is now, with no history
void FixTLSPHState::set_arrays(int i)
{
  double unwrap[3];
  domain->unmap(atom->x[i], atom->image[i], unwrap);
  for (int k = 0; k < NSTATE; k++) state[i][k] = 0.0;
  for (int k = 0; k < 3; k++) state[i][X0 + k] = unwrap[k];
  state[i][VOL0] = state[i][VOLINIT] = volume_given;
  state[i][FTOT] = state[i][FTOT + 4] = state[i][FTOT + 8] = 1.0;
  state[i][SHAPE] = state[i][SHAPE + 1] = state[i][SHAPE + 2] = 1.0;
  npartner[i] = 0;
}

void FixTLSPHState::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(state[j], state[i], NSTATE * sizeof(double));
  npartner[j] = npartner[i];
  memcpy(partner[j], partner[i], ntags(i) * sizeof(tagint));
  memcpy(bond[j], bond[i], npartner[i] * NBOND * sizeof(double));
}

/* ---------------------------------------------------------------------- */

int FixTLSPHState::pack_atom(int i, double *buf)
{
  int m = 0;
  for (int k = 0; k < NSTATE; k++) buf[m++] = state[i][k];
  buf[m++] = npartner[i];
  for (int p = 0; p < ntags(i); p++) buf[m++] = ubuf(partner[i][p]).d;
  for (int k = 0; k < npartner[i] * NBOND; k++) buf[m++] = bond[i][k];
  return m;
}

int FixTLSPHState::unpack_atom(int i, const double *buf)
{
  int m = 0;
  for (int k = 0; k < NSTATE; k++) state[i][k] = buf[m++];
  npartner[i] = static_cast<int>(buf[m++]);
  if (ntags(i) > maxpartner)
    error->one(FLERR, "Fix tlsph/state: atom with {} partners exceeds capacity {}", ntags(i),
               maxpartner);
  for (int p = 0; p < ntags(i); p++) partner[i][p] = (tagint) ubuf(buf[m++]).i;
  for (int k = 0; k < npartner[i] * NBOND; k++) bond[i][k] = buf[m++];
  return m;
}

int FixTLSPHState::pack_exchange(int i, double *buf)
{
  return pack_atom(i, buf);
}

int FixTLSPHState::unpack_exchange(int nlocal, double *buf)
{
  return unpack_atom(nlocal, buf);
}

/* ----------------------------------------------------------------------
   restart: global record = value count, layout version, partner capacity, built flag,
   the pair's work tallies summed over ranks; per-atom record = length, then the same
   values as an exchange
------------------------------------------------------------------------- */

void FixTLSPHState::write_restart(FILE *fp)
{
  double loc[NWORK] = {0.0, 0.0, 0.0, 0.0}, all[NWORK];
  loc[0] = tally.plastic;
  loc[1] = tally.viscous;
  loc[2] = tally.hourglass;
  loc[3] = tally.fracture;
  MPI_Allreduce(loc, all, NWORK, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0) {
    double list[NGLOBAL] = {NGLOBAL - 1.0, (double) RESTART_VERSION, (double) maxpartner,
                            (double) built, all[0], all[1], all[2], all[3]};
    int size = NGLOBAL * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), NGLOBAL, fp);
  }
}

void FixTLSPHState::restart(char *buf)
{
  auto *list = (double *) buf;
  int version = static_cast<int>(list[1]);
  if (version != RESTART_VERSION || static_cast<int>(list[0]) != NGLOBAL - 1)
    error->all(FLERR,
               "Fix tlsph/state: restart file holds state layout version {}, this plugin "
               "reads version {}; rerun from the input with this plugin version",
               version, RESTART_VERSION);
  set_maxpartner(static_cast<int>(list[2]));
  built = static_cast<int>(list[3]);
  const bool root = comm->me == 0;    // the totals continue on rank 0
  tally.plastic = root ? list[4] : 0.0;
  tally.viscous = root ? list[5] : 0.0;
  tally.hourglass = root ? list[6] : 0.0;
  tally.fracture = root ? list[7] : 0.0;
}

int FixTLSPHState::pack_restart(int i, double *buf)
{
  int n = pack_atom(i, buf + 1);
  buf[0] = n + 1;
  return n + 1;
}

void FixTLSPHState::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  unpack_atom(nlocal, &extra[nlocal][m + 1]);
}

int FixTLSPHState::size_restart(int nlocal)
{
  return 2 + NSTATE + ntags(nlocal) + npartner[nlocal] * NBOND;
}

int FixTLSPHState::maxsize_restart()
{
  return 2 + NSTATE + maxpartner * (1 + NBOND);
}

/* ---------------------------------------------------------------------- */

void FixTLSPHState::forward_volume()
{
  tlsph_forward_comm(comm, mirror, this);
}

int FixTLSPHState::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                     int * /*pbc*/)
{
  for (int i = 0; i < n; i++) buf[i] = state[list[i]][VOL0];
  return n;
}

void FixTLSPHState::unpack_forward_comm(int n, int first, double *buf)
{
  for (int i = 0; i < n; i++) state[first + i][VOL0] = buf[i];
}

double FixTLSPHState::memory_usage()
{
  double bytes = (double) nmax * NSTATE * sizeof(double);
  bytes += (double) nmax * sizeof(int);
  bytes += (double) nmax * maxpartner * (sizeof(tagint) + sizeof(int) + NBOND * sizeof(double));
  return bytes;
}
