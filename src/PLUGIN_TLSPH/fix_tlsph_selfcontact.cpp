/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/selfcontact
   Particles i, j of the group that are not reference partners touch when their distance
   r < R_i + R_j (R = H_p r_c, r_c = radius or l0/2 as in fix tlsph/die):
     delta = R_i + R_j - r,  R* = R_i R_j / (R_i + R_j),  m* = m_i m_j / (m_i + m_j)
     f = 16/15 E_c sqrt(R*) delta^(3/2) - 2 zeta sqrt(m* k) (v_ij . n),  f >= 0,
     k = 8/5 E_c sqrt(R* delta), along n = (x_i - x_j)/r.
   Each owned atom evaluates its own side from a full neighbor list (ghosts never get a
   force), and the two sides are bitwise opposite, so momentum holds to round-off.
   At every reneighboring the non-partners within R_i + R_j + skin are kept as candidates;
   in an intact billet every close neighbor is a partner, and the per-step cost is nil.
   A new contact event is a particle that starts touching a non-partner (fold indicator).
   Energy: the contacts take up -sum_i (F_i,n + F_i,n+1)/2 . dx_i over a step (F_i: the
   total contact force on i, dx_i = dt v(n+1/2)), the stored part U(delta) of each pair
   plus what the damping dissipated.
------------------------------------------------------------------------- */

#include "fix_tlsph_selfcontact.h"

#include "tlsph_args.h"
#include "tlsph_contact.h"
#include "tlsph_kernel.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "fix_tlsph_symmetry.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int RESTART_VERSION = 2;

FixTLSPHSelfContact::FixTLSPHSelfContact(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), Ec(0.0), Hp(1.0), radius(0.0), damping(0.0), state(nullptr),
    list(nullptr), peratom(nullptr), events(0.0), econtact(0.0), reduced(0)
{
  TLSPH::KeywordSet given(lmp, "Fix tlsph/selfcontact");
  int iarg = 3;
  while (iarg < narg) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix tlsph/selfcontact", error);
    const std::string key = arg[iarg];
    given.once(key);
    double *dest = key == "stiffness" ? &Ec : key == "hertz" ? &Hp : key == "radius" ? &radius
        : key == "damping" ? &damping : nullptr;
    if (!dest)
      error->all(FLERR, "Unknown fix tlsph/selfcontact keyword '{}'; expected stiffness, "
                        "hertz, radius or damping", key);
    const double value = *dest = TLSPH::arg_number(lmp, "fix tlsph/selfcontact", key, arg[iarg + 1]);
    if ((key == "damping" && value < 0.0) || (key != "damping" && !(value > 0.0)))
      error->all(FLERR, "Fix tlsph/selfcontact {} must be {} 0, got {}", key,
                 key == "damping" ? ">=" : ">", value);
    iarg += 2;
  }
  if (Ec <= 0.0) error->all(FLERR, "Fix tlsph/selfcontact needs the contact stiffness: stiffness E_c");

  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = NCOL;
  peratom_freq = 1;
  restart_global = 1;
  restart_peratom = 1;
  comm_forward = 1;
  maxexchange = NCOL;
  for (double &g : global) g = 0.0;
  for (double &t : tally) t = 0.0;

  FixTLSPHSelfContact::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixTLSPHSelfContact::~FixTLSPHSelfContact()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(peratom);
}

int FixTLSPHSelfContact::setmask()
{
  return POST_FORCE;
}

void FixTLSPHSelfContact::init()
{
  auto fixes = modify->get_fix_by_style("^tlsph/state$");
  if (fixes.size() != 1)
    error->all(FLERR, "Fix tlsph/selfcontact needs the partner lists of one fix tlsph/state");
  state = dynamic_cast<FixTLSPHState *>(fixes[0]);
  if (!comm->ghost_velocity) error->all(FLERR, "Fix tlsph/selfcontact requires 'comm_modify vel yes'");
  neighbor->add_request(this, NeighConst::REQ_FULL);
}

void FixTLSPHSelfContact::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

void FixTLSPHSelfContact::setup(int vflag)
{
  update_radii();
  double rmax = 0.0, rall;
  for (int i = 0; i < atom->nlocal; i++) rmax = std::max(rmax, rad[i]);
  MPI_Allreduce(&rmax, &rall, 1, MPI_DOUBLE, MPI_MAX, world);
  if (2.0 * rall + neighbor->skin > neighbor->cutneighmax)
    error->all(FLERR, "Fix tlsph/selfcontact: contact distance 2 R = {} plus skin exceeds the "
                      "neighbor cutoff {}", 2.0 * rall, neighbor->cutneighmax);
  build_candidates();
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

// contact radii of owned atoms (from the reference volume unless given), then ghosts
void FixTLSPHSelfContact::update_radii()
{
  rad.assign(atom->nmax, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    if (radius > 0.0) {
      rad[i] = Hp * radius;
      continue;
    }
    double vol = state->state[i][FixTLSPHState::VOL0];
    if (vol <= 0.0) vol = state->state[i][FixTLSPHState::VOLINIT];
    rad[i] = vol > 0.0 ? Hp * 0.5 * TLSPH::spacing(vol, domain->dimension) : 0.0;
  }
  tlsph_forward_comm(comm, state->mirror, this);
}

bool FixTLSPHSelfContact::is_partner(int i, int j) const
{
  const tagint tj = state->key_of(j);
  if (tj == atom->tag[i]) return true;    // a periodic image of itself
  const tagint *p = state->partner[i];
  for (int k = 0; k < state->npartner[i]; k++)
    if (p[k] == tj) return true;
  return false;
}

// candidates: group atoms within R_i + R_j + skin that are not partners (CSR by atom)
void FixTLSPHSelfContact::build_candidates()
{
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double skin = neighbor->skin;
  first.assign(nlocal + 1, 0);
  cand.clear();
  for (int i = 0; i < nlocal; i++) {
    first[i] = cand.size();
    if (!(mask[i] & groupbit)) continue;
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = list->firstneigh[i][jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double cut = rad[i] + rad[j] + skin;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      if (dx * dx + dy * dy + dz * dz < cut * cut && !is_partner(i, j)) cand.push_back(j);
    }
  }
  first[nlocal] = cand.size();
}

/* ---------------------------------------------------------------------- */

void FixTLSPHSelfContact::post_force(int /*vflag*/)
{
  if (neighbor->ago == 0 && !update->setupflag) {
    update_radii();
    build_candidates();
  }
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type;
  const bool advance = !update->setupflag;
  for (double &t : tally) t = 0.0;

  const bool keep = update->setupflag && prev_read;
  const double dt = update->dt;
  for (int i = 0; i < atom->nlocal; i++) {
    double *pa = peratom[i];
    const double before = pa[NCONTACT], fold[3] = {pa[FX], pa[FX + 1], pa[FX + 2]};
    for (int k = 0; k < NCOL; k++) pa[k] = 0.0;
    if (!(atom->mask[i] & groupbit)) continue;
    const double mi = rmass ? rmass[i] : mass[type[i]];
    for (int c = first[i]; c < first[i + 1]; c++) {
      const int j = cand[c];
      const double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double r = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double delta = rad[i] + rad[j] - r;
      if (!(delta > 0.0) || r == 0.0) continue;
      const double Rs = rad[i] * rad[j] / (rad[i] + rad[j]);
      const double mj = rmass ? rmass[j] : mass[type[j]];
      const double ms = mi * mj / (mi + mj);
      const double vn = ((v[i][0] - v[j][0]) * d[0] + (v[i][1] - v[j][1]) * d[1] +
                         (v[i][2] - v[j][2]) * d[2]) / r;
      const double fn = TLSPH::hertz_force(Ec, Rs, delta, damping, ms, vn);
      for (int a = 0; a < 3; a++) {
        f[i][a] += fn * d[a] / r;
        pa[FX + a] += fn * d[a] / r;
      }
      pa[NCONTACT] += 1.0;
      tally[2] = std::max(tally[2], delta);
      tally[3] += TLSPH::hertz_energy(Ec, Rs, delta);
    }
    if (keep)    // the restart's forces are those the first step pairs with its own
      for (int a = 0; a < 3; a++) pa[FX + a] = fold[a];
    if (advance)
      for (int a = 0; a < 3; a++) econtact -= 0.5 * (fold[a] + pa[FX + a]) * dt * v[i][a];
    if (pa[NCONTACT] > 0.0) {
      tally[0] += 1.0;
      tally[1] += pa[NCONTACT];
      if (before == 0.0 && advance) events += 1.0;
    }
  }
  if (advance) prev_read = 0;
  reduced = 0;
}

/* ----------------------------------------------------------------------
   global vector: 1 particles in self-contact, 2 self-contacting pairs, 3 new self-contact
   events so far, 4 largest overlap of the step, 5 energy taken up by the contacts so far,
   6 elastic energy stored in them now (each pair counted once); 5 - 6 is what the damping
   has dissipated
------------------------------------------------------------------------- */

double FixTLSPHSelfContact::compute_vector(int n)
{
  if (!reduced) {
    double loc[5] = {tally[0], tally[1], events, econtact, tally[3]}, all[5];
    MPI_Allreduce(loc, all, 5, MPI_DOUBLE, MPI_SUM, world);
    global[0] = all[0];
    global[1] = 0.5 * all[1];
    global[2] = all[2];
    global[4] = all[3];
    global[5] = 0.5 * all[4];
    MPI_Allreduce(&tally[2], &global[3], 1, MPI_DOUBLE, MPI_MAX, world);
    reduced = 1;
  }
  return global[n];
}

/* ---------------------------------------------------------------------- */

int FixTLSPHSelfContact::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = rad[list_[k]];
  return n;
}

void FixTLSPHSelfContact::unpack_forward_comm(int n, int first_, double *buf)
{
  for (int k = 0; k < n; k++) rad[first_ + k] = buf[k];
}

void FixTLSPHSelfContact::grow_arrays(int nmax)
{
  memory->grow(peratom, nmax, NCOL, "tlsph/selfcontact:peratom");
  array_atom = peratom;
}

void FixTLSPHSelfContact::copy_arrays(int i, int j, int)
{
  memcpy(peratom[j], peratom[i], NCOL * sizeof(double));
}

void FixTLSPHSelfContact::set_arrays(int i)
{
  for (int k = 0; k < NCOL; k++) peratom[i][k] = 0.0;
}

int FixTLSPHSelfContact::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NCOL; k++) buf[k] = peratom[i][k];
  return NCOL;
}

int FixTLSPHSelfContact::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NCOL; k++) peratom[nlocal][k] = buf[k];
  return NCOL;
}

// restart: global record = -version (below any event count of older files), the event
// count and the contact energy; per-atom record = length, then the NCOL columns
void FixTLSPHSelfContact::write_restart(FILE *fp)
{
  double loc[2] = {events, econtact}, list[3];
  MPI_Allreduce(loc, &list[1], 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  list[0] = -RESTART_VERSION;
  const int size = 3 * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 3, fp);
}

void FixTLSPHSelfContact::restart(char *buf)
{
  const auto *list = (double *) buf;
  if (static_cast<int>(-list[0]) != RESTART_VERSION)
    error->all(FLERR, "Fix tlsph/selfcontact: restart record version {}, this plugin reads {}",
               list[0] < 0.0 ? static_cast<int>(-list[0]) : 1, RESTART_VERSION);
  events = comm->me == 0 ? list[1] : 0.0;
  econtact = comm->me == 0 ? list[2] : 0.0;
  prev_read = 1;
}

int FixTLSPHSelfContact::pack_restart(int i, double *buf)
{
  buf[0] = NCOL + 1;
  for (int k = 0; k < NCOL; k++) buf[k + 1] = peratom[i][k];
  return NCOL + 1;
}

void FixTLSPHSelfContact::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < NCOL; k++) peratom[nlocal][k] = extra[nlocal][m++];
}

int FixTLSPHSelfContact::size_restart(int)
{
  return NCOL + 1;
}

int FixTLSPHSelfContact::maxsize_restart()
{
  return NCOL + 1;
}
