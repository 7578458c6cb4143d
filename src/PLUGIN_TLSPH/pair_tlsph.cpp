/* ----------------------------------------------------------------------
   TLSPH plugin: pair_style tlsph
   One step of the Total-Lagrangian SPH solid (Manson 2019, 2.1.1-2.1.4, Algorithm 1):
   per particle the kernel-corrected F and F-dot over its reference partners, the polar
   decomposition, the unrotated constitutive update and the PK1 stress; per bond the PK1
   force and, where a scene asks for them, viscosity and hourglass control.
   Every bond force is evaluated by the bond owner only and applied as +f/-f (newton on),
   so no per-step ghost data beyond x and v is needed and momentum holds to round-off.
------------------------------------------------------------------------- */

#include "pair_tlsph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "fix_tlsph_symmetry.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include "tlsph_args.h"
#include "tlsph_coeff.h"
#include "tlsph_effects.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <mpi.h>
#include <string>
#include <type_traits>

using namespace LAMMPS_NS;
using namespace TLSPH;
using Col = FixTLSPHState::Column;
using BCol = FixTLSPHState::BondColumn;

static constexpr int NBOND = FixTLSPHState::NBOND;
static constexpr double HG_PLASTIC_STRAIN = 1.0e-3;    // hourglass switches to its viscous form

// stored elastic energy of a particle: EOS part over V_init plus J V0 s:s / 4G
static inline double elastic_energy(const Material &m, const Mat3 &s, double J, double vol0,
                                    double volinit)
{
  return volinit * eos_energy(m, J * vol0 / volinit) + J * vol0 * s.squaredNorm() / (4.0 * m.G);
}

PairTLSPH::PairTLSPH(LAMMPS *lmp) :
    Pair(lmp), state(nullptr),
    tripratio(nullptr), bodies_by_molecule(false), list_build(nullptr), tally_requested(0),
    dt_crit(0.0), dt_damp(1.0e300), damping_requested(false), maxwarn(10), reset_up(0.0),
    reset_length(0.0), nmax_trip(0), spacing_stale(true), consistency_on(false)
{
  single_enable = 0;
  restartinfo = 1;
  manybody_flag = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  comm_forward = 3;    // ghosts' failed flags, their consistency factors or X0
  comm_reverse = 3;    // hourglass force on ghosts, for the hourglass work
  cut_factor = 1.5;
}

PairTLSPH *PairTLSPH::find(LAMMPS *lmp, const char *required_by)
{
  auto *pair = dynamic_cast<PairTLSPH *>(lmp->force->pair_match("^tlsph$", 0));
  if (!pair && required_by) lmp->error->all(FLERR, "{} requires pair_style tlsph", required_by);
  return pair;
}

PairTLSPH::~PairTLSPH()
{
  memory->destroy(tripratio);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

/* ----------------------------------------------------------------------
   pair_style tlsph [kernel wendland|cubic|spiky] [cut_factor f]
------------------------------------------------------------------------- */

void PairTLSPH::settings(int narg, char **arg)
{
  KeywordSet given(lmp, "Pair tlsph pair_style");
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style tlsph", error);
    given.once(arg[iarg]);
    if (strcmp(arg[iarg], "kernel") == 0) {
      if (!parse_kernel(arg[iarg + 1], kernel.kind))
        error->all(FLERR, "Pair tlsph kernel '{}' unknown; expected wendland, cubic or spiky",
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "cut_factor") == 0) {
      cut_factor = arg_number(lmp, "pair_style tlsph", "cut_factor", arg[iarg + 1]);
      if (cut_factor < 1.0)
        error->all(FLERR, "Pair tlsph cut_factor must be >= 1, got {}", arg[iarg + 1]);
    } else
      error->all(FLERR, "Unknown pair_style tlsph keyword '{}'; expected kernel or cut_factor",
                 arg[iarg]);
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I I rho0 R E E nu NU [sub-model keywords]: the types I get one material;
   its keywords and their checks are in tlsph_coeff.cpp
------------------------------------------------------------------------- */

void PairTLSPH::coeff(int narg, char **arg)
{
  if (narg < 2) utils::missing_cmd_args(FLERR, "pair_coeff tlsph", error);
  if (!allocated) {
    allocated = 1;
    const int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
    for (int i = 0; i <= n; i++)
      for (int j = 0; j <= n; j++) setflag[i][j] = 0;
    mat.assign(n + 1, Material());
  }
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  if (ilo != jlo || ihi != jhi)
    error->all(FLERR, "Pair tlsph coefficients are per type: use pair_coeff I I (got {} {})",
               arg[0], arg[1]);

  const Material m = read_coeff(lmp, narg, arg, 2);    // tlsph_coeff.cpp: the sub-models
  for (int i = ilo; i <= ihi; i++) {
    mat[i] = m;
    for (int j = 1; j <= atom->ntypes; j++) setflag[i][j] = setflag[j][i] = (mat[j].set ? 1 : 0);
  }
}

/* ---------------------------------------------------------------------- */

void PairTLSPH::init_style()
{
  damping_requested = false;    // fix tlsph/integrate cfl asks again in its init
  if (!atom->tag_enable) error->all(FLERR, "Pair tlsph requires atom IDs");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "Pair tlsph requires an atom map: use 'atom_modify map array' before the box");
  if (force->newton_pair == 0) error->all(FLERR, "Pair tlsph requires 'newton on'");
  if (!comm->ghost_velocity) error->all(FLERR, "Pair tlsph requires 'comm_modify vel yes'");
  auto fixes = modify->get_fix_by_style("^tlsph/state$");
  if (fixes.size() != 1)
    error->all(FLERR, "Pair tlsph requires one fix tlsph/state, e.g. 'fix state all tlsph/state'");
  state = dynamic_cast<FixTLSPHState *>(fixes[0]);
  // LAMMPS gives a fix its restart data by ID: under another ID the state is new
  if (!restart_state_id.empty() && !state->built && restart_state_id != state->id)
    error->all(FLERR,
               "Pair tlsph: the restart file holds the particles' reference configuration and "
               "history in fix tlsph/state '{}', but this input defines it as '{}'; use 'fix {} "
               "{} tlsph/state' to continue the run (under another ID the history is lost)",
               restart_state_id, state->id, restart_state_id, group->names[state->igroup]);
  if (!atom->rmass_flag)
    for (int t = 1; t <= atom->ntypes; t++)
      if (mat[t].set && !atom->mass_setflag[t])
        error->all(FLERR, "Pair tlsph: type {} has no mass; set it with the mass command", t);
  kernel.dim = domain->dimension;
  bodies_by_molecule = atom->molecule_flag;    // separate molecules never become partners
  // partners are found in a full list built when they are (occasional), or in the list
  // the volume consistency needs every step, which then serves both
  consistency_on = false;
  for (int t = 1; t <= atom->ntypes; t++) consistency_on = consistency_on || mat[t].consistency > 0.0;
  neighbor->add_request(this, NeighConst::REQ_FULL | (consistency_on ? 0 : NeighConst::REQ_OCCASIONAL));
  if (consistency_on && (domain->xperiodic || domain->yperiodic || domain->zperiodic))
    error->all(FLERR, "Pair tlsph consistency needs non-periodic boundaries (it compares "
                      "reference positions, which are unwrapped)");

  // largest support radius per type, from the atoms present (volume given or mass/rho0)
  const int nt = atom->ntypes;
  std::vector<double> hloc(nt + 1, 0.0), hall(nt + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & state->groupbit) || !mat[atom->type[i]].set) continue;
    hloc[atom->type[i]] = std::max(hloc[atom->type[i]], support_radius(i));
  }
  MPI_Allreduce(hloc.data(), hall.data(), nt + 1, MPI_DOUBLE, MPI_MAX, world);
  if (*std::max_element(hall.begin(), hall.end()) <= 0.0)
    error->all(FLERR,
               "Pair tlsph: the group '{}' of fix {} holds no particle of a type with "
               "pair_coeff, so there is no support radius to size the cutoff; create the "
               "particles before the run or check the group",
               group->names[state->igroup], state->id);
  hmax_type = hall;
}

void PairTLSPH::init_list(int, NeighList *ptr)
{
  list_build = list = ptr;
}

double PairTLSPH::init_one(int i, int j)
{
  if (!mat[i].set || !mat[j].set)
    error->all(FLERR, "Pair tlsph: no pair_coeff for type {}", mat[i].set ? j : i);
  // ghosts must reach every partner while bonds stretch: cut_factor x support radius
  double cut = cut_factor * std::max(hmax_type[i], hmax_type[j]);
  if (cut <= 0.0) cut = 1.0e-6;
  return cut;
}

bool PairTLSPH::has_damping() const
{
  for (const auto &t : mat)
    if (t.set && (t.q1 > 0.0 || t.q2 > 0.0 || t.Hg > 0.0)) return true;
  return false;
}

// support radius of atom i: skr x particle spacing, spacing = volume^(1/dim)
double PairTLSPH::support_radius(int i) const
{
  const int t = atom->type[i];
  double vol = state->state[i][Col::VOL0];
  if (vol <= 0.0) vol = (atom->rmass_flag ? atom->rmass[i] : atom->mass[t]) / mat[t].rho0;
  return mat[t].skr * spacing(vol, domain->dimension);
}

/* ----------------------------------------------------------------------
   reference partners and their constant bond data (Eq. 6-7), from the current
   configuration, which becomes the reference one
------------------------------------------------------------------------- */

void PairTLSPH::build_partners(const std::vector<char> *only)
{
  spacing_stale = near.stale = true;    // V0 changes here (first build, resets)
  double **x = atom->x;
  int *mask = atom->mask;
  tagint *tag = atom->tag;
  double **st = state->state;
  const int nlocal = atom->nlocal;
  const int gbit = state->groupbit;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & gbit)) continue;
    if (st[i][Col::VOL0] <= 0.0) {
      const int t = atom->type[i];
      st[i][Col::VOL0] = (atom->rmass_flag ? atom->rmass[i] : atom->mass[t]) / mat[t].rho0;
    }
    if (st[i][Col::CROWD] <= 0.0) st[i][Col::CROWD] = 1.0;
    if (st[i][Col::VOLINIT] <= 0.0) {
      st[i][Col::VOLINIT] = st[i][Col::VOL0];
      st[i][Col::TEMP] = mat[atom->type[i]].T_init;    // first build only
    }
  }
  state->forward_volume();
  if (!consistency_on) neighbor->build_one(list_build);    // else current since the last reneighboring

  const int inum = list_build->inum;
  int *ilist = list_build->ilist, *numneigh = list_build->numneigh;
  int **firstneigh = list_build->firstneigh;
  const int dim = domain->dimension;
  auto rebuild = [&](int i) { return (mask[i] & gbit) && (!only || (*only)[i]); };
  // the volume-consistency ratio of the ending reference period carries over the reset
  if (consistency_on && state->built) {
    forward_reference();    // the X0 of the ending period, ghosts included
    for (int i = 0; i < nlocal; i++) {
      Mat3 F;
      double phi, phi_aff;
      if (rebuild(i) && mat[atom->type[i]].consistency > 0.0 && state->npartner[i] > 0 &&
          deformation(i, F) &&
          consistency_sums(i, F, list->firstneigh[i], list->numneigh[i], phi, phi_aff, nullptr))
        st[i][Col::CROWD] *= phi / phi_aff;
    }
  }
  for (int ii = 0; ii < inum; ii++) {    // the initial volume fraction, at the first build
    const int i = ilist[ii];
    if ((mask[i] & gbit) && st[i][Col::PHI0] <= 0.0)
      st[i][Col::PHI0] = volume_fraction(i, firstneigh[i], numneigh[i], &st[0][Col::VOL0],
                                         FixTLSPHState::NSTATE);
  }

  if (!state->built) check_coincident(ilist, inum, numneigh, firstneigh);

  // broken bonds never heal: their tags follow the active partners and are excluded
  std::vector<std::vector<tagint>> broken(nlocal);
  for (int i = 0; i < nlocal; i++)
    if (rebuild(i) && state->ntags(i) > state->npartner[i])
      broken[i].assign(state->partner[i] + state->npartner[i], state->partner[i] + state->ntags(i));
  auto is_broken = [&](int i, tagint t) {
    return std::find(broken[i].begin(), broken[i].end(), t) != broken[i].end();
  };

  // visit the partners of i within scale x h_ij in the current (= new reference) positions
  auto for_partners = [&](int i, double scale, auto &&visit) {
    const double hi = support_radius(i);
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      if (!(mask[j] & gbit) || body_of(j) != body_of(i)) continue;
      if (!broken[i].empty() && is_broken(i, state->key_of(j))) continue;
      const double h = scale * 0.5 * (hi + support_radius(j));
      const Vec3 dX(x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]);
      const double r = dX.norm();
      if (r > 0.0 && r < h) visit(j, dX, r, h);
    }
  };
  // uncorrected shape matrix M = sum_j V_j X_ij (x) grad W (Eq. 7) and the partner count
  auto shape = [&](int i, double scale, Mat3 &M) {
    int n = 0;
    M.setZero();
    for_partners(i, scale, [&](int j, const Vec3 &dX, double r, double h) {
      M += shape_vector(st[j][Col::VOL0], kernel.dw(r, h), dX, r) * dX.transpose();
      n++;
    });
    if (dim == 2) M(2, 2) = 1.0;
    return n;
  };

  // a particle whose neighbourhood degenerated (sharp sheared corners at a reset) widens
  // its support in steps of 20 %
  std::vector<double> scale(nlocal, 1.0);
  int maxp = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!rebuild(i)) continue;
    Mat3 M;
    int n = shape(i, 1.0, M);
    // widened bonds keep 20 % of stretch room below the ghost cutoff
    const double smax = 0.8 * cut_factor * hmax_type[atom->type[i]] / support_radius(i);
    while (!well_shaped(M, n, dim) && scale[i] * 1.2 <= smax) n = shape(i, scale[i] *= 1.2, M);
    maxp = std::max(maxp, n + (int) broken[i].size());
  }
  int maxall;
  MPI_Allreduce(&maxp, &maxall, 1, MPI_INT, MPI_MAX, world);
  if (only)
    state->grow_partners(maxall);
  else {
    state->set_maxpartner(maxall);
    for (int i = 0; i < nlocal; i++) state->npartner[i] = 0;
  }

  std::vector<tagint> few;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!rebuild(i)) continue;
    int n = 0;
    for_partners(i, scale[i], [&](int j, const Vec3 &dX, double r, double h) {
      double *b = state->bond[i] + n * NBOND;
      b[BCol::B_V] = st[j][Col::VOL0];
      b[BCol::B_WL] = st[j][Col::VOL0] * kernel.w(r, h) / r;
      b[BCol::B_DW] = kernel.dw(r, h);
      for (int k = 0; k < 3; k++) b[BCol::B_DX + k] = dX[k];
      state->partner[i][n++] = state->key_of(j);
    });
    state->npartner[i] = n;
    st[i][Col::NPARTNER] = n;
    std::vector<tagint> t(state->partner[i], state->partner[i] + n);
    std::sort(t.begin(), t.end());
    if (std::adjacent_find(t.begin(), t.end()) != t.end())
      error->one(FLERR,
                 "Pair tlsph: atom {} has a partner and its periodic image inside its support: "
                 "periodic box lengths must exceed twice the support radius",
                 tag[i]);
    std::copy(broken[i].begin(), broken[i].end(), state->partner[i] + n);
    if (!correct_gradients(i)) few.push_back(tag[i]);
    double unwrap[3];
    domain->unmap(x[i], atom->image[i], unwrap);
    for (int k = 0; k < 3; k++) st[i][Col::X0 + k] = unwrap[k];
  }
  report_bad(few, "too few partners for a kernel correction (pseudo-inverse used: their F "
                  "measures no stretch off their partners' plane or line and can invert; "
                  "their supports widened to at most 0.8 x cut_factor x the support radius, "
                  "and a larger pair_style tlsph cut_factor gives them more room)");
  state->built = 1;
  resolve_partners();
}

// particles created twice in the same place (a lattice filled twice) have a bond of no
// length, which carries no force: the pair would run with both, silently
void PairTLSPH::check_coincident(const int *ilist, int inum, const int *numneigh,
                                 int *const *firstneigh)
{
  double **x = atom->x;
  const int gbit = state->groupbit;
  bigint n = 0;
  tagint first = MAXTAGINT;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(atom->mask[i] & gbit)) continue;
    const double tiny = 1.0e-9 * support_radius(i);
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = firstneigh[i][jj] & NEIGHMASK;
      if (!(atom->mask[j] & gbit)) continue;
      const Vec3 d(x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]);
      if (d.norm() < tiny) {
        n++;
        first = std::min(first, atom->tag[i]);
        break;
      }
    }
  }
  bigint nall;
  tagint firstall;
  MPI_Allreduce(&n, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  MPI_Allreduce(&first, &firstall, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (nall > 0)
    error->all(FLERR,
               "Pair tlsph: {} particles sit at the same position as another particle (atom {} "
               "the first): were atoms created twice in the same place?",
               nall, firstall);
}

double PairTLSPH::volume_fraction(int i, const int *jlist, int jnum, const double *vol,
                                  int stride) const
{
  double **x = atom->x;
  const int gbit = state->groupbit;
  const double vi = vol[(size_t) i * stride];
  const double h = mat[atom->type[i]].skr * spacing(vi, domain->dimension);
  double phi = vi * kernel.w(0.0, h);
  for (int jj = 0; jj < jnum; jj++) {
    const int j = jlist[jj] & NEIGHMASK;
    if (!(atom->mask[j] & gbit)) continue;
    const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 < h * h) phi += vol[(size_t) j * stride] * kernel.w(std::sqrt(r2), h);
  }
  return phi;
}

// shape matrix correction over i's active bonds (Eq. 6-8): M = sum_j V_j X_ij (x) grad W,
// g_ij = V_j M^-T grad W, so that sum_j X_ij (x) g_ij = I; false if M had to be
// pseudo-inverted (partners on a line or plane)
bool PairTLSPH::correct_gradients(int i)
{
  const int n = state->npartner[i], dim = domain->dimension;
  double *bd = state->bond[i];
  Mat3 M = Mat3::Zero();
  for (int p = 0; p < n; p++) {
    const double *b = bd + p * NBOND;
    const Vec3 dX(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]);
    M += shape_vector(b[BCol::B_V], b[BCol::B_DW], dX, dX.norm()) * dX.transpose();
  }
  if (dim == 2) M(2, 2) = 1.0;
  const bool ok = well_shaped(M, n, dim);
  const Mat3 MinvT = ok ? Mat3(M.inverse().transpose())
                        : Mat3(M.completeOrthogonalDecomposition().pseudoInverse().transpose());
  for (int p = 0; p < n; p++) {
    double *b = bd + p * NBOND;
    const Vec3 dX(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]);
    const Vec3 g = MinvT * shape_vector(b[BCol::B_V], b[BCol::B_DW], dX, dX.norm());
    for (int k = 0; k < 3; k++) b[BCol::B_G + k] = g[k];
  }
  return ok;
}

// the correction needs partners spread over all directions, not on a line or plane
bool PairTLSPH::well_shaped(const Mat3 &M, int n, int dim)
{
  if (n < dim + 1) return false;
  if (dim == 2) {
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(M.block<2, 2>(0, 0)).singularValues();
    return sv[1] > 0.05 * sv[0];
  }
  const Vec3 sv = Eigen::JacobiSVD<Mat3>(M).singularValues();
  return sv[2] > 0.05 * sv[0];
}

// partner tags -> local indices of the closest image, once per reneighboring
void PairTLSPH::resolve_partners()
{
  int *mask = atom->mask;
  const int gbit = state->groupbit;
  const double cutghost2 = neighbor->cutneighmax * neighbor->cutneighmax;
  auto dist2 = [](const double *a, const double *b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  std::vector<tagint> lost;
  // the longest of the bonds found too long: its length over the bond's support radius,
  // its reference length over the support radius, and the two IDs (for the message)
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  int nmissing = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & gbit)) continue;
    for (int p = 0; p < state->npartner[i]; p++) {
      // the closest image of the partner, then (a bond across symmetry planes) its mirror
      const tagint key = state->partner[i][p];
      int j = atom->map(FixTLSPHState::partner_id(key));
      if (j >= 0) j = domain->closest_image(i, j);
      const int planes = FixTLSPHState::partner_planes(key);
      if (j >= 0 && planes) j = state->mirror ? state->mirror->image(j, planes) : -1;
      // beyond the ghost cutoff counts as lost on any rank count, found locally or not
      const double d2 = j >= 0 ? dist2(atom->x[i], atom->x[j]) : 0.0;
      if (j < 0 || d2 > cutghost2) {
        lost.push_back(atom->tag[i]);
        if (j < 0)
          nmissing++;
        else {
          const double *b = state->bond[i] + p * NBOND;
          const double r0 = Vec3(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]).norm();
          const double h = 0.5 * (support_radius(i) + support_radius(j));
          const double r = std::sqrt(d2);
          if (r / h > worst[0]) {
            worst[0] = r / h;
            worst[1] = r0 / h;
            worst[2] = atom->tag[i];
            worst[3] = FixTLSPHState::partner_id(key);
          }
        }
        j = i;    // inert until the error below
      }
      state->jlocal[i][p] = j;
    }
  }
  int nlost = lost.size(), nall;
  MPI_Allreduce(&nlost, &nall, 1, MPI_INT, MPI_SUM, world);
  if (nall) {
    report_bad(lost, "a partner beyond the ghost cutoff");
    int nmiss_all;
    MPI_Allreduce(&nmissing, &nmiss_all, 1, MPI_INT, MPI_SUM, world);
    struct { double r; int rank; } mine{worst[0], comm->me}, top;
    MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
    MPI_Bcast(worst, 4, MPI_DOUBLE, top.rank, world);
    // atoms that left through a fixed or shrink-wrapped boundary are gone from every rank
    bigint here = atom->nlocal, now;
    MPI_Allreduce(&here, &now, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    const std::string gone = now < atom->natoms
        ? fmt::format("; {} atoms have left the box (lost through a boundary): their partners "
                      "cannot be found",
                      atom->natoms - now)
        : std::string();
    const std::string far = worst[0] > 0.0
        ? fmt::format("; the longest bond, of atoms {} and {}, is {:.3g} x its support radius "
                      "({:.3g} x in the reference configuration)",
                      (tagint) worst[2], (tagint) worst[3], worst[0], worst[1])
        : std::string();
    const std::string missing = nmiss_all > 0
        ? fmt::format("; {} of them not among their rank's atoms and ghosts", nmiss_all)
        : std::string();
    error->all(FLERR,
               "Pair tlsph: {} partners are beyond the ghost cutoff (cut_factor {} x support "
               "radius){}{}{}: raise pair_style tlsph cut_factor, the neighbor skin or "
               "comm_modify cutoff, or reset the reference configuration (fix tlsph/reset)",
               nall, cut_factor, far, missing, gone);
  }
}

// count bad particles on all ranks and log the first IDs, never stop silently
void PairTLSPH::report_bad(const std::vector<tagint> &ids, const char *what)
{
  int n = ids.size(), nall;
  MPI_Allreduce(&n, &nall, 1, MPI_INT, MPI_SUM, world);
  if (nall == 0) return;
  const int nsend = std::min(n, maxwarn);
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Gather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<tagint> all;
  if (comm->me == 0) {
    int tot = 0;
    for (int p = 0; p < comm->nprocs; p++) displs[p] = (tot += counts[p]) - counts[p];
    all.resize(tot);
  }
  MPI_Gatherv(ids.data(), nsend, MPI_LMP_TAGINT, all.data(), counts.data(), displs.data(),
              MPI_LMP_TAGINT, 0, world);
  if (comm->me == 0) {
    std::string list;
    for (size_t k = 0; k < all.size() && k < (size_t) maxwarn; k++)
      list += " " + std::to_string(all[k]);
    error->warning(FLERR, "Pair tlsph step {}: {} particles with {}; IDs:{}{}", update->ntimestep,
                   nall, what, list, nall > maxwarn ? " ..." : "");
  }
}

/* ---------------------------------------------------------------------- */

template <size_t... FL> constexpr auto PairTLSPH::eval_table(std::index_sequence<FL...>)
{
  using Eval = void (PairTLSPH::*)(const std::vector<char> &);
  return std::array<Eval, sizeof...(FL)>{&PairTLSPH::eval<FL>...};
}

void PairTLSPH::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  seed_hg = !state->built;    // a setup seeds the last hourglass force only when it builds
  if (!state->built) build_partners();
  else if (neighbor->ago == 0) resolve_partners();
  if (spacing_stale || neighbor->ago == 0) refresh_spacing();    // V0 or atom order changed
  // the effects each type asks for; the scene's own: the tallies and the reset trigger
  int fl = tally_requested ? OUT : 0, any = 0;
  bool fail_particle = false;
  if (reset_up > 0.0 || reset_length > 0.0) {
    fl |= TRIP;
    if (atom->nmax > nmax_trip) {
      nmax_trip = atom->nmax;
      memory->grow(tripratio, nmax_trip, "tlsph:tripratio");
    }
    for (int i = 0; i < atom->nlocal; i++) tripratio[i] = 0.0;
  }
  std::vector<int> type_fl(atom->ntypes + 1, fl);
  for (int t = 1; t <= atom->ntypes; t++) {
    if (mat[t].q1 > 0.0 || mat[t].q2 > 0.0) type_fl[t] |= VISC;
    if (mat[t].Hg > 0.0) type_fl[t] |= HG;
    if (mat[t].failure.any()) type_fl[t] |= FAIL;
    fail_particle = fail_particle || mat[t].failure.particle();
    any |= type_fl[t];
  }
  if (fail_particle) tlsph_forward_comm(comm, state->mirror, this);    // ghosts' failed flags
  // the step's loop, instantiated for exactly the effects a type asks for: one pass per
  // distinct set over the particles of those types, so a type pays only for its own
  dt_crit = dt_damp = 1.0e300;
  if (consistency_on) consistency_prepare();
  if (fl & OUT) state->tally.elastic = 0.0;
  if ((fl & OUT) && (any & HG)) hgforce.assign(3 * (atom->nlocal + atom->nghost), 0.0);
  static constexpr auto table = eval_table(std::make_index_sequence<32>{});
  std::vector<char> these(atom->ntypes + 1, 0);
  for (int t = 1; t <= atom->ntypes; t++) {
    // a pass for the first type of each set, over every type with that set
    if (std::find(type_fl.begin() + 1, type_fl.begin() + t, type_fl[t]) != type_fl.begin() + t)
      continue;
    for (int u = 1; u <= atom->ntypes; u++) these[u] = type_fl[u] == type_fl[t];
    (this->*table[type_fl[t]])(these);
  }
  if ((fl & OUT) && (any & HG)) tally_hourglass_work(!update->setupflag);
  if (consistency_on) consistency_forces();
  if (vflag_fdotr) virial_fdotr_compute();
}

// l0 of every local particle, so that a step takes no cube root per particle
void PairTLSPH::refresh_spacing()
{
  const int nlocal = atom->nlocal;
  l0_local.resize(nlocal);
  for (int i = 0; i < nlocal; i++) l0_local[i] = spacing(state->state[i][Col::VOL0], domain->dimension);
  spacing_stale = false;
}

// Volume consistency (pair_coeff consistency kc). The SPH volume fraction of particle i over
// all its TLSPH neighbours, partners or not, phi_i = sum_j V_j W(|x_ij|, h_i), is compared with
// the same sum for the neighbourhood moved affinely by i's deformation gradient since the last
// reset, phi_aff_i = sum_j V_j W(|F_i X_ij|, h_i), X_ij the separation in that reference: their
// ratio is exactly 1 for any homogeneous deformation, however distorted (the lattice
// quadrature error of phi cancels), and above 1 where particles pack denser than the motion of
// their neighbourhood explains: pairs and clusters that F does not see, or material that is
// not bonded (a fold, another body) passing in. The ratio is carried over resets as
// C_i = S_i phi_i / phi_aff_i (S_i, column CROWD, takes the ratio at each reset), and particle i
// stores E_i = 1/2 kc K V_i max(C_i - 1, 0)^2. The force is its exact gradient: through phi,
// central pair forces (P_i V_j W'(r, h_i) + P_j V_i W'(r, h_j)) (x_j - x_i) / r with
// P = kc K V (C - 1)+ C / phi; through phi_aff, which depends on the positions only by F_i, the
// force A_i Q_i g_ik on each partner k (minus their sum on i), A = kc K V (C - 1)+ C / phi_aff,
// Q_i = sum_j V_j W'(|F X_ij|) n_ij (x) X_ij, n_ij = F X_ij / |F X_ij|. Energy, momentum and
// angular momentum are conserved; the energy counts as stored elastic energy. Volumes and
// supports are the reference ones (V0, h = skr V0^(1/dim)).
bool PairTLSPH::consistency_sums(int i, const Mat3 &F, const int *jlist, int jnum, double &phi,
                                 double &phi_aff, Mat3 *Q) const
{
  return consistency_sums(i, F, jlist, jnum, &state->state[0][Col::VOL0], FixTLSPHState::NSTATE,
                          support_radius(i), &phi, phi_aff, Q);
}

// the sums with the reference volumes V0_j = v0[j * stride] and i's support h; without phi
// only the affine sum (the step takes phi from consistency_phi)
bool PairTLSPH::consistency_sums(int i, const Mat3 &F, const int *jlist, int jnum,
                                 const double *v0, int stride, double h, double *phi,
                                 double &phi_aff, Mat3 *Q) const
{
  // x as a flat array (LAMMPS allocates it as one block): one load less per neighbour
  const double *x = atom->x[0];
  const int gbit = state->groupbit, *mask = atom->mask;
  const double h2 = h * h;
  const KernelAt K = kernel.at(h);
  const double w0 = v0[(size_t) i * stride] * K.w(0.0);
  const Vec3 Xi(xref.data() + 3 * (size_t) i), xi(x + 3 * (size_t) i);
  // the sums in locals: through the references the compiler would store and reload them
  // every neighbour (they might alias the positions)
  double sum = w0, sum_aff = w0;
  Mat3 q = Mat3::Zero();
  for (int jj = 0; jj < jnum; jj++) {
    const int j = jlist[jj] & NEIGHMASK;
    if (!(mask[j] & gbit)) continue;
    const double vj = v0[(size_t) j * stride];
    if (phi) {
      const double r2 = (Vec3(x + 3 * (size_t) j) - xi).squaredNorm();
      if (r2 < h2) sum += vj * K.w(std::sqrt(r2));
    }
    const Vec3 dX = Vec3(xref.data() + 3 * (size_t) j) - Xi, a = F * dX;
    const double ra2 = a.squaredNorm();
    if (ra2 < h2 && ra2 > 0.0) {
      const double ra = std::sqrt(ra2);
      sum_aff += vj * K.w(ra);
      if (Q) q.noalias() += ((vj * K.dw_over_r(ra)) * a) * dX.transpose();
    }
  }
  if (phi) *phi = sum;
  phi_aff = sum_aff;
  if (Q) *Q = q;
  return phi_aff > 0.0;
}

// reference positions of local and ghost TLSPH atoms (the state's X0), for the affine sums
void PairTLSPH::forward_reference()
{
  xref.resize(3 * (size_t) atom->nmax);
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) xref[3 * i + k] = state->state[i][Col::X0 + k];
  comm_mode = REFERENCE;
  tlsph_forward_comm(comm, state->mirror, this, FixTLSPHSymmetry::POINTS);
  comm_mode = FAILED;
}

// what the consistency terms need before the step's particles are evaluated: whether the
// neighbours of the consistency sums must be chosen again (a reneighbouring or a reset), and
// then the ghosts' V0 and X0 (which change only then), the supports and the pairs; then
// every particle's phi
void PairTLSPH::consistency_prepare()
{
  double **x = atom->x;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost, gbit = state->groupbit;
  const int *mask = atom->mask;
  cfac.assign(atom->nmax, 0.0);    // per atom: P (the supports are near.h)
  if (neighbor->ago == 0 || near.xbuild.size() < 3 * (size_t) nall) {
    near.xbuild.resize(3 * (size_t) nall);
    for (int j = 0; j < nall; j++)
      for (int d = 0; d < 3; d++) near.xbuild[3 * j + d] = x[j][d];
    near.stale = true;
  }
  if (near.j.size() != (size_t) nlocal) near.stale = true;
  if (near.stale) {
    state->forward_volume();    // V0 of the ghosts
    forward_reference();
    near.h.resize(nall);
    near.v0.resize(nall);
    for (int j = 0; j < nall; j++) {
      near.h[j] = (mask[j] & gbit) ? support_radius(j) : 0.0;
      near.v0[j] = state->state[j][Col::VOL0];
    }
    near.j.resize(nlocal);
    near.F.resize(nlocal);
    near.slack2.assign(nlocal, -1.0);    // none chosen with an F yet
    consistency_pairs();
  }
  consistency_phi();
}

// The pairs of the current-configuration terms (phi and the central forces) until the next
// reneighbouring, each once: for local i, the neighbours j > i (ghosts included) within
// max(h_i, h_j) + skin at the last neighbour build (a pair that comes within max(h_i, h_j)
// before the next build was within that distance at this one), of which at least one side
// has the consistency (the phi of a particle without it is not used)
void PairTLSPH::consistency_pairs()
{
  const int nlocal = atom->nlocal, gbit = state->groupbit, *mask = atom->mask, *type = atom->type;
  auto has = [&](int j) { return mat[type[j]].consistency > 0.0; };
  const double *xb = near.xbuild.data(), skin = neighbor->skin;
  near.pairs.resize(nlocal);
  for (int i = 0; i < nlocal; i++) {
    auto &out = near.pairs[i];
    out.clear();
    if (!(mask[i] & gbit)) continue;
    const int *jlist = list->firstneigh[i], jnum = list->numneigh[i];
    const Vec3 xi(xb + 3 * (size_t) i);
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (j < i || !(mask[j] & gbit) || !(has(i) || has(j))) continue;
      const double reach = std::max(near.h[i], near.h[j]) + skin;
      if ((Vec3(xb + 3 * (size_t) j) - xi).squaredNorm() < reach * reach) out.push_back(j);
    }
  }
}

// phi_i = sum_j V_j W(|x_ij|, h_i) of every local particle, over the pairs: each pair's
// distance once, for both sides (a ghost's own phi is its rank's)
void PairTLSPH::consistency_phi()
{
  const double *x = atom->x[0], *v0 = near.v0.data(), *h = near.h.data();
  const int nlocal = atom->nlocal;
  near.phi.assign(nlocal, 0.0);
  double *phi = near.phi.data();
  for (int i = 0; i < nlocal; i++) {
    if (h[i] <= 0.0) continue;    // not a TLSPH particle
    const double hi = h[i], vi = v0[i];
    const KernelAt Ki = kernel.at(hi);
    const Vec3 xi(x + 3 * (size_t) i);
    double sum = phi[i] + vi * Ki.w(0.0);
    for (const int j : near.pairs[i]) {
      const double r2 = (Vec3(x + 3 * (size_t) j) - xi).squaredNorm(), hj = h[j];
      if (!(r2 < std::max(hi, hj) * std::max(hi, hj))) continue;
      const double r = std::sqrt(r2);
      sum += v0[j] * Ki.w(r);
      if (j < nlocal) phi[j] += vi * (hj == hi ? Ki : kernel.at(hj)).w(r);
    }
    phi[i] = sum;
  }
}

// The volume consistency of particle i at the step's F (eval, before its bond forces): its
// factor P for the central pair forces (cfac) and its energy; returned A_i Q_i, the force
// through phi_aff, A_i Q_i g_ik on each partner k and minus their sum on i, which has the form
// of the stress term A g_ik of i's bonds and is subtracted from that A
Mat3 PairTLSPH::consistency_stress(int i, const Mat3 &F)
{
  const Material &m = mat[atom->type[i]];
  if (near.stale || !((F - near.F[i]).squaredNorm() < near.slack2[i])) consistency_near(i, F);
  Mat3 Q;
  double phi_aff;
  if (!consistency_sums(i, F, near.j[i].data(), near.j[i].size(), near.v0.data(), 1, near.h[i],
                        nullptr, phi_aff, &Q))
    return Mat3::Zero();
  const double phi = near.phi[i];
  double *st = state->state[i];
  const double C = st[Col::CROWD] * phi / phi_aff, excess = std::max(C - 1.0, 0.0);
  const double k = m.consistency * m.K * st[Col::VOL0], e = 0.5 * k * excess * excess;
  cfac[i] = k * excess * C / phi;
  if (tally_requested) state->tally.elastic += e;
  if (eflag_global) eng_vdwl += e;
  if (eflag_atom) eatom[i] += e;
  return (k * excess * C / phi_aff) * Q;
}

// the central pair forces of the consistency (through phi), after every particle's factor
// P is known, the ghosts' included: equal and opposite, over the pairs (consistency_pairs),
// so a pair of local atoms once and a pair with a ghost once on each side for its local atom
void PairTLSPH::consistency_forces()
{
  double **x = atom->x, **f = atom->f;
  const double *v0 = near.v0.data();
  const int gbit = state->groupbit, *mask = atom->mask, nlocal = atom->nlocal;
  const int inum = list->inum, *ilist = list->ilist;
  comm_mode = CONSISTENCY;
  tlsph_forward_comm(comm, state->mirror, this);
  comm_mode = FAILED;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(mask[i] & gbit)) continue;
    const double pi = cfac[i], hi = near.h[i], vi = v0[i];
    const KernelAt Ki = kernel.at(hi);
    Vec3 fi = Vec3::Zero();
    for (const int j : near.pairs[i]) {
      const double pj = cfac[j], hj = near.h[j];
      if (pi == 0.0 && pj == 0.0) continue;
      const Vec3 dx(x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]);
      const double r2 = dx.squaredNorm(), hmax = std::max(pi > 0.0 ? hi : 0.0, pj > 0.0 ? hj : 0.0);
      if (r2 >= hmax * hmax) continue;
      const double r = std::sqrt(r2);
      double c = 0.0;    // (dW/dr) / r of each side, within its support
      if (pi > 0.0) c += pi * v0[j] * Ki.dw_over_r(r);
      if (pj > 0.0 && r < hj) c += pj * vi * (hj == hi ? Ki : kernel.at(hj)).dw_over_r(r);
      const Vec3 fij = c * dx;
      fi += fij;
      if (j < nlocal)
        for (int d = 0; d < 3; d++) f[j][d] -= fij[d];
    }
    for (int d = 0; d < 3; d++) f[i][d] += fi[d];
  }
  near.stale = false;
}

// The neighbours of i that can enter its affine sum, in the order of the neighbour list (so
// that the sum is the same as over the whole list): those that i's F moves within 1.1 h_i.
// An excluded j stays outside h_i under any F' with |F' - F| < (|F X_ij| - h_i) / |X_ij|; the
// smallest such bound is the slack, past which i's neighbours are chosen again.
void PairTLSPH::consistency_near(int i, const Mat3 &F)
{
  const int gbit = state->groupbit, *mask = atom->mask;
  const int *jlist = list->firstneigh[i], jnum = list->numneigh[i];
  const double hi = near.h[i];
  const Vec3 Xi(xref.data() + 3 * (size_t) i);
  auto &out = near.j[i];
  out.clear();
  double slack = 1.0e300;
  for (int jj = 0; jj < jnum; jj++) {
    const int j = jlist[jj] & NEIGHMASK;
    if (!(mask[j] & gbit)) continue;
    const Vec3 dX = Vec3(xref.data() + 3 * (size_t) j) - Xi;
    const double ra = (F * dX).norm();
    if (ra < 1.1 * hi)
      out.push_back(j);
    else
      slack = std::min(slack, (ra - hi) / dX.norm());
  }
  near.F[i] = F;
  near.slack2[i] = slack * slack;
}

int PairTLSPH::pack_forward_comm(int n, int *ids, double *buf, int, int *)
{
  if (comm_mode == REFERENCE) {
    for (int k = 0; k < n; k++)
      for (int d = 0; d < 3; d++) buf[3 * k + d] = xref[3 * (size_t) ids[k] + d];
    return 3 * n;
  }
  if (comm_mode == CONSISTENCY) {
    for (int k = 0; k < n; k++) buf[k] = cfac[ids[k]];
    return n;
  }
  for (int k = 0; k < n; k++) buf[k] = state->state[ids[k]][Col::FAILED];
  return n;
}

void PairTLSPH::unpack_forward_comm(int n, int first, double *buf)
{
  if (comm_mode == REFERENCE) {
    for (int k = 0; k < 3 * n; k++) xref[3 * (size_t) first + k] = buf[k];
    return;
  }
  if (comm_mode == CONSISTENCY) {
    for (int k = 0; k < n; k++) cfac[first + k] = buf[k];
    return;
  }
  for (int k = 0; k < n; k++) state->state[first + k][Col::FAILED] = buf[k];
}

int PairTLSPH::pack_reverse_comm(int n, int first, double *buf)
{
  for (int k = 0; k < 3 * n; k++) buf[k] = hgforce[3 * first + k];
  return 3 * n;
}

void PairTLSPH::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int k = 0; k < n; k++)
    for (int c = 0; c < 3; c++) hgforce[3 * list[k] + c] += buf[3 * k + c];
}

// hourglass work by the trapezoid rule over the step: the hourglass forces on the
// particles went from F(n) to F(n+1) while x moved by dt v(n+1/2), so the work they did
// is dt (F(n) + F(n+1))/2 . v(n+1/2); the energy they took is minus that. Per particle
// (after the ghosts' shares come home), not per bond: 3 doubles per particle of history.
void PairTLSPH::tally_hourglass_work(bool advance)
{
  tlsph_reverse_comm(comm, state->mirror, this, FixTLSPHSymmetry::VECTORS);
  double **v = atom->v, **st = state->state;
  const double dt = update->dt;
  for (int i = 0; i < atom->nlocal; i++) {
    double *prev = &st[i][Col::HGPREV];
    const double *now = &hgforce[3 * i];
    if (advance)
      for (int k = 0; k < 3; k++) state->tally.hourglass -= 0.5 * dt * (prev[k] + now[k]) * v[i][k];
    if (advance || seed_hg)
      for (int k = 0; k < 3; k++) prev[k] = now[k];
  }
}

// remove the bonds listed in gone (ascending) from i's active list; their tags join the
// broken tags after the active ones, and the kernel correction is renormalised
void PairTLSPH::break_bonds(int i, const std::vector<int> &gone)
{
  const int n = state->npartner[i], nb = state->ntags(i) - n;
  tagint *tags = state->partner[i];
  double *bd = state->bond[i];
  int *jl = state->jlocal[i];
  std::vector<tagint> brk(tags + n, tags + n + nb);
  int keep = 0;
  size_t g = 0;
  for (int p = 0; p < n; p++) {
    if (g < gone.size() && gone[g] == p) {
      brk.push_back(tags[p]);
      g++;
      continue;
    }
    if (keep != p) {
      tags[keep] = tags[p];
      jl[keep] = jl[p];
      std::copy(bd + p * NBOND, bd + (p + 1) * NBOND, bd + keep * NBOND);
    }
    keep++;
  }
  std::copy(brk.begin(), brk.end(), tags + keep);
  state->npartner[i] = keep;
  state->state[i][Col::NPARTNER] = keep;
  state->state[i][Col::NBROKEN] = brk.size();
  correct_gradients(i);
}

// energy i's broken bonds take with them: its stored energy e before the break
// minus the energy at the F of its remaining bonds (renormalised correction, Eq. 8)
double PairTLSPH::fracture_energy(int i, const Mat3 &s, double e) const
{
  Mat3 F;
  if (!deformation(i, F)) return e;    // an inverted particle stores nothing (as in eval)
  const double *st = state->state[i];
  return e - elastic_energy(mat[atom->type[i]], s, F.determinant(), st[Col::VOL0], st[Col::VOLINIT]);
}

void PairTLSPH::set_reset_trigger(double up, double length)
{
  reset_up = up;
  reset_length = length;
}

int PairTLSPH::body_of(int i) const
{
  return bodies_by_molecule ? static_cast<int>(atom->molecule[i]) : 0;
}

// F of particle i in the current configuration, Eq. 8 (the step's kinematics stage)
bool PairTLSPH::deformation(int i, Mat3 &F) const
{
  Kinematics k;
  Bonds none;
  std::vector<int> gone;
  kinematics<0>(i, k, none, gone);
  F = k.F;
  return F.determinant() > 0.0;
}

// EOS pressure of particle i at det F = J since the last reset, from its total volume
// ratio J V0 / V_init and the specific internal energy its plastic heating added,
// cp (T - T_init)
double PairTLSPH::pressure(int i, double J) const
{
  const double *st = state->state[i];
  const Material &m = mat[atom->type[i]];
  const double e = m.heating.on() ? m.heating.cp * (st[Col::TEMP] - m.T_init) : 0.0;
  return eos_pressure(m, J * st[Col::VOL0] / st[Col::VOLINIT], e);
}

// x_i + F_i d with F_i = sum_j x_ij (x) g_ij (Eq. 8): w_j = g_ij . d, w_i = 1 - sum_j w_j
void PairTLSPH::extrapolation_weights(int i, const Vec3 &d,
                                      std::vector<std::pair<int, double>> &w) const
{
  const int n = state->npartner[i];
  w.resize(n + 1);
  double sum = 0.0;
  for (int p = 0; p < n; p++) {
    const double *g = state->bond[i] + p * NBOND + BCol::B_G;
    const double wj = g[0] * d[0] + g[1] * d[1] + g[2] * d[2];
    w[p + 1] = {state->jlocal[i][p], wj};
    sum += wj;
  }
  w[0] = {i, 1.0 - sum};
}

// Cauchy stress of particle i at its deformation F (Eq. 19) from the unrotated deviator and
// the EOS; zero for an inverted particle, which gets no stress force either
Mat3 PairTLSPH::cauchy_stress(int i, const Mat3 &F) const
{
  Mat3 R, U;
  const double J = F.determinant();
  if (!(J > 0.0) || !polar_decomposition(F, R, U)) return Mat3::Zero();
  return TLSPH::cauchy_stress(R, sym_from6(&state->state[i][Col::SDEV]), pressure(i, J));
}

// hourglass error of particle i (Eq. 16-17, this side): the mean of |F X_ij - x_ij| / |X_ij|
// over its partners, weighted by V_j W(|X_ij|) = B_WL |X_ij|
double PairTLSPH::hourglass_error(int i, const Mat3 &F) const
{
  double **x = atom->x;
  const Vec3 xi(x[i][0], x[i][1], x[i][2]);
  double num = 0.0, den = 0.0;
  for (int p = 0; p < state->npartner[i]; p++) {
    const int j = state->jlocal[i][p];
    const double *b = state->bond[i] + p * NBOND;
    const Vec3 dX(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]);
    const Vec3 dx = Vec3(x[j][0], x[j][1], x[j][2]) - xi;
    num += b[BCol::B_WL] * (F * dX - dx).norm();
    den += b[BCol::B_WL] * dX.norm();
  }
  return den > 0.0 ? num / den : 0.0;
}

/* ----------------------------------------------------------------------
   the step of one particle in three stages: kinematics (Eq. 8-9), the constitutive update
   (Eq. 10-11, 19-25) and the bond forces (Eq. 12 plus the enabled effects, Eq. 13-18).
   FL, the effects the step evaluates, is a template argument: an effect no type asks for
   is compiled out of the loop. (Forcing the stages inline, always_inline, made the bench
   scene execute 11 % more instructions; as the compiler leaves them, 0.5 % fewer than the
   loop written in one piece.)
------------------------------------------------------------------------- */

// Eq. 8-9: F and F-dot of particle i from its corrected gradients; on the way, what the
// enabled effects need of its bonds: the separations and relative velocities (VISC, HG),
// the largest change of a bond's separation (TRIP), the bonds that fail (FAIL)
template <int FL>
void PairTLSPH::kinematics(int i, Kinematics &k, Bonds &bs, std::vector<int> &gone) const
{
  using CMap3 = Eigen::Map<const Vec3>;
  // x, v as flat arrays (LAMMPS allocates each as one block): one load less per partner
  const double *x0 = atom->x[0], *v0 = atom->v[0];
  const Vec3 xi = CMap3(x0 + 3 * i), vi = CMap3(v0 + 3 * i);
  const int n = state->npartner[i];
  const int *jl = state->jlocal[i];
  const double *bd = state->bond[i];
  double **st = state->state;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int *type = atom->type;
  const Material &m = mat[atom->type[i]];
  // F and Fd summed in locals as nine pairs (F_ab, Fd_ab), one vector register each: two
  // 3 x 3 sums did not fit the registers beside the bond's data and were spilled every
  // bond (and in k the compiler, which cannot tell that k does not alias x, v or the bond
  // data, would store them back every bond)
  Eigen::Vector2d FFd[3][3];    // (F_ab, Fd_ab)
  for (auto &row : FFd)
    for (auto &e : row) e.setZero();
  double trip2 = 0.0;
  for (int p = 0; p < n; p++) {
    const int j = jl[p];
    const double *b = bd + p * NBOND;
    const Vec3 g(b[BCol::B_G], b[BCol::B_G + 1], b[BCol::B_G + 2]);
    const Vec3 dx = CMap3(x0 + 3 * j) - xi;
    const Vec3 dv = CMap3(v0 + 3 * j) - vi;
    for (int a = 0; a < 3; a++) {
      const Eigen::Vector2d w(dx[a], dv[a]);
      for (int c = 0; c < 3; c++) FFd[a][c] += w * g[c];
    }
    if (FL & (VISC | HG)) {
      bs.sep[p] = dx;
      bs.rel[p] = dv;
      bs.r2[p] = dx.squaredNorm();
    }
    if (FL & VISC) {
      bs.vr[p] = dv.dot(dx);
      bs.mj[p] = rmass ? rmass[j] : mass[type[j]];
    }
    if (FL & (TRIP | FAIL)) {
      const Vec3 dX(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]);
      if (FL & TRIP)    // reset trigger: change of the pair separation
        trip2 = std::max(trip2, (dx - dX).squaredNorm());
      if (FL & FAIL) {    // separation: the bond's stretch, or either side has failed
        const FailureStretch &fs = m.failure.get<FailureStretch>();
        if ((fs.on() && fs.bond_fails(dx.norm(), dX.norm())) || st[i][Col::FAILED] > 0.0 ||
            st[j][Col::FAILED] > 0.0)
          gone.push_back(p);
      }
    }
  }
  for (int a = 0; a < 3; a++)
    for (int c = 0; c < 3; c++) {
      k.F(a, c) = FFd[a][c][0];
      k.Fd(a, c) = FFd[a][c][1];
    }
  if (domain->dimension == 2) k.F(2, 2) = 1.0;
  k.trip2 = trip2;
}

// Eq. 10-11 and 19-25 for particle i at the kinematics k: the rotation R of F = R U, the
// unrotated rate of deformation, the deviatoric update with radial return (history moves
// only when advance), the EOS pressure, the Cauchy stress and A = V_i P_i; the plastic
// and stored energies where an output asks. False for an inverted particle (det F <= 0).
template <int FL>
bool PairTLSPH::constitutive(int i, const Kinematics &k, bool advance, Constitutive &c)
{
  const Material &m = mat[atom->type[i]];
  double *st = state->state[i];
  const double J = k.F.determinant();
  Mat3 U;
  if (!(J > 0.0) || !polar_decomposition(k.F, c.R, U)) return false;
  const Mat3 Finv = k.F.inverse();
  // the stretch of the CFL length: sqrt(3 / sum 1/lambda_k^2) over the principal stretches
  // (|F^-1|^2 = tr C^-1), at most 1; for a neighbourhood flattened to lambda along one
  // direction about sqrt(3) lambda: an isotropic set of gradients g pushed forward to the
  // current configuration, F^-T g, is that much longer in the mean square
  c.stretch = std::min(1.0, std::sqrt(3.0 / Finv.squaredNorm()));
  const double vol0 = st[Col::VOL0];
  const double p_eos = pressure(i, J);
  c.J = J;
  c.L = k.Fd * Finv;
  c.s = sym_from6(&st[Col::SDEV]);
  double deps = 0.0;
  if (advance) {
    const double dt = update->dt;
    const Mat3 d = c.R.transpose() * (0.5 * (c.L + c.L.transpose())) * c.R;
    deps = update_deviator(m, d, dt, c.s, st[Col::EPSP], st[Col::EPSP_RATE], st[Col::TEMP]);
    sym_to6(c.s, &st[Col::SDEV]);
    st[Col::EPSP] += deps;
    st[Col::EPSP_RATE] = deps / dt;
    if (deps > 0.0) {
      const double wp = std::sqrt(1.5 * c.s.squaredNorm()) * deps;    // per current volume
      if (m.heating.on())
        st[Col::TEMP] += m.heating.rise(wp, J * vol0, atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]]);
      if (FL & OUT) state->tally.plastic += wp * J * vol0;
    }
  }
  const Mat3 sigma = TLSPH::cauchy_stress(c.R, c.s, p_eos);    // Eq. 19
  c.A = (vol0 * J) * sigma * Finv.transpose();                  // V_i P_i
  if ((FL & FAIL) && advance && st[Col::FAILED] == 0.0 && m.failure.particle()) {
    const Mat3 Ftot = k.F * mat_from9(&st[Col::FTOT]);
    const FailureInput in{st[Col::EPSP], deps, st[Col::EPSP_RATE], sigma, Ftot, st[Col::DAMAGE]};
    if (m.failure.particle_fails(in)) st[Col::FAILED] = 1.0;    // its bonds go next step
  }
  c.e = 0.0;    // stored elastic energy of i, when an output or tally needs it
  if ((FL & OUT) || eflag_either) {
    c.e = elastic_energy(m, c.s, J, vol0, st[Col::VOLINIT]);
    if (FL & OUT) state->tally.elastic += c.e;
    if (eflag_global) eng_vdwl += c.e;
    if (eflag_atom) eatom[i] += c.e;
  }
  return true;
}

// Eq. 12 and the enabled effects: the force of each bond of particle i on i and its
// partner (the stress term A g_ij, viscosity Eq. 13-14, hourglass control Eq. 16-18);
// damp gets sum_j c_ij e_ij (x) e_ij of the velocity-damping forces where the time step
// limit is measured
template <int FL>
void PairTLSPH::bond_forces(int i, const Kinematics &k, const Constitutive &c, Bonds &bs,
                            bool advance, Mat3 &damp)
{
  const Material &m = mat[atom->type[i]];
  double *f0 = atom->f[0];
  double **st = state->state;
  const int n = state->npartner[i];
  const int *jl = state->jlocal[i];
  const double *bd = state->bond[i];
  const double dt = update->dt, vol0 = st[i][Col::VOL0], J = c.J;
  const bool damp_dt = damping_requested;
  const double h = m.skr * l0_local[i];
  // viscosity of this side, scaled by the switch where the type asks for it
  const double vsw = ((FL & VISC) && m.visc_switch) ? viscosity_switch(c.L, m.c0, h) : 1.0;
  const double q1 = vsw * m.q1, q2 = vsw * m.q2;
  // hourglass: elastic form (Eq. 18) until the particle flows plastically (eps_p above
  // 1e-3, the switch MACHDYN uses), then the viscous form; or elastic throughout
  const bool hg_plastic = !m.hg_elastic && st[i][Col::EPSP] > HG_PLASTIC_STRAIN;
  const double hgc = 0.25 * m.Hg * vol0 * (hg_plastic ? m.rho0 * m.c0 : m.E);
  if (FL & VISC) {    // the viscosity's scalars first, in a loop without branches (vectorised)
    const double vol = J * vol0, c0 = m.c0, *r2 = bs.r2.data(), *vr = bs.vr.data(),
                 *mj = bs.mj.data();
    double *visc = bs.visc.data(), *rate = bs.rate.data();
    if (damp_dt)
      for (int p = 0; p < n; p++)
        visc[p] = viscosity_factor(r2[p], vr[p], bd[p * NBOND + BCol::B_DW], h, vol, mj[p], c0,
                                   q1, q2, rate[p]);
    else
      for (int p = 0; p < n; p++)
        visc[p] = viscosity_factor(r2[p], vr[p], bd[p * NBOND + BCol::B_DW], h, vol, mj[p], c0,
                                   q1, q2);
  }
  // what the bonds add up on i, in locals: summed through i's arrays or the references, the
  // compiler would store and reload them every bond (they might alias the forces)
  Vec3 fi = Vec3::Zero(), fhi = Vec3::Zero();
  double wvisc = 0.0;                                    // viscous work, this step
  double d00 = 0.0, d11 = 0.0, d22 = 0.0, d01 = 0.0, d02 = 0.0, d12 = 0.0;    // damp
  double *hgf = (FL & OUT) && (FL & HG) ? hgforce.data() : nullptr;
  for (int p = 0; p < n; p++) {
    const int j = jl[p];
    const double *b = bd + p * NBOND;
    const Vec3 g(b[BCol::B_G], b[BCol::B_G + 1], b[BCol::B_G + 2]);
    Vec3 fij = c.A * g;    // Eq. 12, this side's term
    if (FL & (VISC | HG)) {
      const Vec3 &dx = bs.sep[p], &dv = bs.rel[p];
      const Vec3 dX(b[BCol::B_DX], b[BCol::B_DX + 1], b[BCol::B_DX + 2]);
      double rate = 0.0;    // the bond's damping rate over r^2 (viscosity + viscous hourglass)
      if (FL & VISC) {
        const Vec3 fv = bs.visc[p] * dx;
        fij += fv;
        if (FL & OUT) wvisc += fv.dot(dv);
        if (damp_dt) rate = bs.rate[p];
      }
      if (FL & HG) {
        double rh = 0.0;
        const Vec3 fh = hg_plastic
            ? hourglass_viscous_force(k.Fd, dX, dx, dv, bs.r2[p], hgc * b[BCol::B_WL],
                                      damp_dt ? &rh : nullptr)
            : hourglass_force(k.F, dX, dx, bs.r2[p], hgc * b[BCol::B_WL]);
        fij += fh;
        rate += rh;
        if (FL & OUT) {    // for its work (tally_hourglass_work)
          fhi += fh;
          Eigen::Map<Vec3>(hgf + 3 * j) -= fh;
        }
      }
      if (damp_dt) {    // sum_j c_ij e_ij (x) e_ij, symmetric
        d00 += rate * dx[0] * dx[0];
        d11 += rate * dx[1] * dx[1];
        d22 += rate * dx[2] * dx[2];
        d01 += rate * dx[0] * dx[1];
        d02 += rate * dx[0] * dx[2];
        d12 += rate * dx[1] * dx[2];
      }
    }
    fi += fij;
    Eigen::Map<Vec3>(f0 + 3 * j) -= fij;
  }
  Eigen::Map<Vec3>(f0 + 3 * i) += fi;
  if ((FL & OUT) && (FL & HG)) Eigen::Map<Vec3>(hgf + 3 * i) += fhi;
  if ((FL & OUT) && (FL & VISC) && advance) state->tally.viscous += dt * wvisc;
  if (damp_dt) damp << d00, d01, d02, d01, d11, d12, d02, d12, d22;
}

template <int FL> void PairTLSPH::eval(const std::vector<char> &these)
{
  const int *mask = atom->mask;
  const double *rmass = atom->rmass, *mass = atom->mass;
  const int nlocal = atom->nlocal, gbit = state->groupbit;
  const bool advance = !update->setupflag;    // history moves only in real time steps
  double dtmin = 1.0e300, dtdamp = 1.0e300;
  std::vector<tagint> bad;
  std::vector<int> gone;
  // this particle's bond separations and relative velocities, gathered once per step
  Bonds bs;
  if (FL & (VISC | HG)) bs.resize(state->maxpartner);

  Kinematics k;
  Constitutive c;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & gbit) || state->npartner[i] == 0 || !these[atom->type[i]]) continue;
    const Material &m = mat[atom->type[i]];
    if (FL & FAIL) gone.clear();
    kinematics<FL>(i, k, bs, gone);
    const double l0 = l0_local[i];
    if (FL & TRIP) {
      const double hsup = m.skr * l0;
      tripratio[i] = std::sqrt(k.trip2) / (reset_length > 0.0 ? reset_length : reset_up * hsup);
    }
    if (!constitutive<FL>(i, k, advance, c)) {
      bad.push_back(atom->tag[i]);
      continue;    // no stress force from an inverted particle; counted and reported
    }
    // CFL limit of this particle: spacing / (dilatational speed + |v|), the spacing l0
    // times its stretch (constitutive): material flattened along one direction (an impact
    // face, the layers under a die) brings its particles closer than l0 while det F stays
    // near 1, and its stiffest mode is that much faster
    const Vec3 vi(atom->v[i][0], atom->v[i][1], atom->v[i][2]);
    dtmin = std::min(dtmin, l0 * c.stretch / (m.c0 + vi.norm()));
    if (consistency_on && m.consistency > 0.0) c.A -= consistency_stress(i, k.F);
    Mat3 damp = Mat3::Zero();
    bond_forces<FL>(i, k, c, bs, advance, damp);
    if ((FL & (VISC | HG)) && damping_requested)
      dtdamp = std::min(dtdamp, damping_dt_limit(damp, rmass ? rmass[i] : mass[atom->type[i]]));

    if ((FL & FAIL) && !gone.empty()) {    // the bonds act this step, then separate
      break_bonds(i, gone);
      if (FL & OUT)
        state->tally.fracture += fracture_energy(i, c.s, c.e);
    }
  }
  dt_crit = std::min(dt_crit, dtmin);
  dt_damp = std::min(dt_damp, dtdamp);
  report_bad(bad, "det F <= 0 (no stress force applied)");
}

// Explicit stability of the velocity-damping forces (viscosity, viscous hourglass), which
// act on v(n+1/2): a damper of rate c/m is stable for dt < 2 m / c. The fastest mode
// (neighbours moving against each other, both sides of each bond acting) has c ~ 4 lambda,
// lambda the largest eigenvalue of particle i's damping tensor. Short reference bonds
// (a reset in a compressed region) raise lambda several-fold.
double PairTLSPH::damping_dt_limit(const Mat3 &damp, double mi)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(damp, Eigen::EigenvaluesOnly);
  const double lam = es.eigenvalues()[2];
  return lam > 0.0 ? mi / (2.0 * lam) : 1.0e300;
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   restart: a magic number and the layout version, the kernel and cut factor, then the
   coefficient names once (Material::each_coefficient) and per type their values. Read
   by name, never by memory layout: a coefficient a newer plugin added takes its default,
   one this plugin does not know stops the run with its name.
------------------------------------------------------------------------- */

static constexpr int RESTART_MAGIC = 0x544c5348;    // "TLSH"
// 3: flow stress tables; 4: the ID of the state fix that holds the particles' history
static constexpr int RESTART_VERSION = 4;    // 2 and 3 are read too

template <class T> static double to_double(const T &x)
{
  if constexpr (std::is_enum_v<T>)
    return static_cast<double>(static_cast<int>(x));
  else
    return static_cast<double>(x);
}

template <class T> static void from_double(T &x, double v)
{
  if constexpr (std::is_enum_v<T>)
    x = static_cast<T>(static_cast<int>(v));
  else if constexpr (std::is_same_v<T, bool>)
    x = v != 0.0;
  else
    x = v;
}

void PairTLSPH::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  std::string names;    // NUL-separated
  int nc = 0;
  Material().each_coefficient([&](const char *name, auto &) {
    names += std::string(name) + '\0';
    nc++;
  });
  const int len = names.size();
  fwrite(&nc, sizeof(int), 1, fp);
  fwrite(&len, sizeof(int), 1, fp);
  fwrite(names.data(), 1, len, fp);
  std::vector<double> val;
  for (int i = 1; i <= atom->ntypes; i++)
    mat[i].each_coefficient([&](const char *, auto &x) { val.push_back(to_double(x)); });
  fwrite(val.data(), sizeof(double), val.size(), fp);
  for (int i = 1; i <= atom->ntypes; i++) {    // the flow stress tables, per type
    const auto &table = mat[i].strength.get<StrengthTable>().table;
    const std::vector<double> flat = table ? table->pack() : std::vector<double>();
    const int n = flat.size();
    fwrite(&n, sizeof(int), 1, fp);
    if (n > 0) fwrite(flat.data(), sizeof(double), n, fp);    // an empty vector's data() may be null
  }
  // the state fix's ID, where it holds a history (after the first partner build)
  const std::string sid = state && state->built ? state->id : "";
  const int slen = sid.size();
  fwrite(&slen, sizeof(int), 1, fp);
  fwrite(sid.data(), 1, slen, fp);
}

void PairTLSPH::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  int head[2] = {0, 0};    // coefficient count, length of their names
  if (comm->me == 0) utils::sfread(FLERR, head, sizeof(int), 2, fp, nullptr, error);
  MPI_Bcast(head, 2, MPI_INT, 0, world);
  std::string names(head[1], '\0');
  std::vector<double> val((size_t) n * head[0]);
  if (comm->me == 0) {
    utils::sfread(FLERR, names.data(), 1, head[1], fp, nullptr, error);
    utils::sfread(FLERR, val.data(), sizeof(double), val.size(), fp, nullptr, error);
  }
  MPI_Bcast(names.data(), head[1], MPI_CHAR, 0, world);
  MPI_Bcast(val.data(), val.size(), MPI_DOUBLE, 0, world);
  std::vector<std::string> in_file;
  for (size_t p = 0; p < names.size(); p = names.find('\0', p) + 1)
    in_file.emplace_back(names.c_str() + p);
  if ((int) in_file.size() != head[0])
    error->all(FLERR, "Pair tlsph: the restart file's coefficient list is damaged");
  std::vector<char> known(head[0], 0);
  Material().each_coefficient([&](const char *name, auto &) {
    for (int c = 0; c < head[0]; c++) known[c] |= in_file[c] == name;
  });
  for (int c = 0; c < head[0]; c++)
    if (!known[c])
      error->all(FLERR,
                 "Pair tlsph: the restart file holds coefficient '{}', which this plugin does "
                 "not know (written by a newer plugin); rerun from the input",
                 in_file[c]);
  mat.assign(n + 1, Material());
  for (int i = 1; i <= n; i++) {
    mat[i].each_coefficient([&](const char *name, auto &x) {
      for (int c = 0; c < head[0]; c++)
        if (in_file[c] == name) from_double(x, val[(size_t) (i - 1) * head[0] + c]);
    });
    if (mat[i].eos.kind < 0 || mat[i].eos.kind >= EOS::count || mat[i].strength.kind < 0 ||
        mat[i].strength.kind >= Strength::count)
      error->all(FLERR, "Pair tlsph: the restart file's type {} has EOS model {} and strength "
                 "model {}; this plugin knows {} and {} (written by a newer plugin?)",
                 i, mat[i].eos.kind, mat[i].strength.kind, EOS::count, Strength::count);
    if (mat[i].set) mat[i].derive();
  }
  for (int i = 1; i <= n; i++) {    // the flow stress tables (none in a version 2 file)
    int len = 0;
    if (comm->me == 0 && restart_version >= 3) utils::sfread(FLERR, &len, sizeof(int), 1, fp, nullptr, error);
    MPI_Bcast(&len, 1, MPI_INT, 0, world);
    std::vector<double> flat(len);
    if (comm->me == 0 && len > 0) utils::sfread(FLERR, flat.data(), sizeof(double), len, fp, nullptr, error);
    MPI_Bcast(flat.data(), len, MPI_DOUBLE, 0, world);
    if (len > 0) {
      try {
        mat[i].strength.get<StrengthTable>().table =
            std::make_shared<const FlowTable>(FlowTable::unpack(flat.data(), len));
      } catch (std::exception &e) {
        error->all(FLERR, "Pair tlsph: {}", e.what());
      }
    }
    if (mat[i].strength.is<StrengthTable>() && !mat[i].strength.get<StrengthTable>().table)
      error->all(FLERR, "Pair tlsph: the restart file has no flow stress table for type {}", i);
  }
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) setflag[i][j] = (i > 0 && j > 0 && mat[i].set && mat[j].set);
  int slen = 0;
  if (comm->me == 0 && restart_version >= 4) utils::sfread(FLERR, &slen, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&slen, 1, MPI_INT, 0, world);
  restart_state_id.assign(slen, '\0');
  if (comm->me == 0 && slen > 0) utils::sfread(FLERR, restart_state_id.data(), 1, slen, fp, nullptr, error);
  MPI_Bcast(restart_state_id.data(), slen, MPI_CHAR, 0, world);
}

void PairTLSPH::write_restart_settings(FILE *fp)
{
  const int head[3] = {RESTART_MAGIC, RESTART_VERSION, static_cast<int>(kernel.kind)};
  fwrite(head, sizeof(int), 3, fp);
  fwrite(&cut_factor, sizeof(double), 1, fp);
}

void PairTLSPH::read_restart_settings(FILE *fp)
{
  int head[3] = {0, 0, 0};
  if (comm->me == 0) {
    utils::sfread(FLERR, head, sizeof(int), 3, fp, nullptr, error);
    if (head[0] == RESTART_MAGIC && head[1] >= 2 && head[1] <= RESTART_VERSION)
      utils::sfread(FLERR, &cut_factor, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(head, 3, MPI_INT, 0, world);
  if (head[0] != RESTART_MAGIC || head[1] < 2 || head[1] > RESTART_VERSION)
    error->all(FLERR,
               "Pair tlsph: the restart file's pair section has layout version {}, this plugin "
               "reads versions 2 to {}; rerun from the input with this plugin version",
               head[0] == RESTART_MAGIC ? head[1] : 1, RESTART_VERSION);
  MPI_Bcast(&cut_factor, 1, MPI_DOUBLE, 0, world);
  kernel.kind = static_cast<KernelKind>(head[2]);
  restart_version = head[1];
}

double PairTLSPH::memory_usage()
{
  double bytes = (double) (hgforce.capacity() + l0_local.capacity() + cfac.capacity() +
                           xref.capacity() + near.slack2.capacity() + near.xbuild.capacity() +
                           near.h.capacity() + near.v0.capacity() + near.phi.capacity()) * sizeof(double);
  bytes += (double) near.F.capacity() * sizeof(Mat3);
  for (const auto &js : near.j) bytes += sizeof(js) + (double) js.capacity() * sizeof(int);
  for (const auto &js : near.pairs) bytes += sizeof(js) + (double) js.capacity() * sizeof(int);
  return bytes;
}
