/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/die
   One rigid die surface from an STL file. The die translates as prescribed (constant or
   variable velocity, or position from variables, with a stroke limit); the particles of
   the group feel a penalty contact force from it, applied in post_force, so the die works
   with any integrator and with a CFL-adaptive time step. No particle is ever moved.

   Per particle i with contact distance R = H_p r (r: radius keyword or l0/2, l0 = V0^(1/3))
   and each contacting face k at distance d_k < R (overlap delta_k = R - d_k):
     normal   f_k = 16/15 E_c sqrt(R) delta_k^(3/2)    (MACHDYN's law; Hertz, E* = 0.8 E_c)
              k_k = df/ddelta = 8/5 E_c sqrt(R delta_k)
     damping  f_k -= 2 zeta sqrt(m_i k_k) (v_rel . n_k), f_k >= 0
     friction incremental tangential spring h (Cundall-Strack) with k_t = sum k_k,
              |h| <= min(mu |F_n|, m_f k A_i), A_i = V0^(2/3)
   With 'surface yes' each contact acts at the particle's surface point x_s = x_i + F_i d
   instead of its centre: a = R phi(s), s^2 = n_f . F_i C F_i^T n_f (n_f the die's
   normal at the contact point, smoothed over the facets, on a crease the closest-point
   direction; C the particle's cell in the frame of the last reset, F_r F_r^T for the
   initial sphere deformed by F_r, the F of the last reset, with its aspect limited by
   the aspect keyword), the half thickness of the cell across the face (phi(s) = s,
   rounded to at most 1.25 beyond s = 1); d = -(a / s^2) C F_i^T n_f, so that
   n_f . F_i d = -a;
   delta = a - d_k. With the weights w of that extrapolation, x_s = sum w_j x_j
   (sum w_j = 1), the force is the gradient of U(delta): f kappa w_j n_f on each partner
   j, f (n - kappa (1 - w_i) n_f + kappa J^T F_i d) on i, kappa = s phi'(s) / phi(s),
   J = dn_f/dx_i (n_f turning as the closest point moves over a curved die). For a
   uniform stress these are the nodal forces of the discrete surface integral that pair
   tlsph's forces imply (on a flat face 1.5 on the first particle layer and -0.5 on the
   second): a homogeneous compression is then in equilibrium with the die, which a load
   on the first layer alone is not (that layer unloads elastically and sticks).
   Energy: the die does work W = sum (F_n + F_n+1)/2 . dD on the particles; the forces
   it puts on the atoms (partners' shares included) do sum (f_n + f_n+1)/2 . dx_i on
   them; the difference is the energy the
   contact takes up (stored penalty energy U = sum U(delta_k), normal damping, friction),
   so that W = change of the billet's energy + contact energy.
   Triangles sit in a BVH built in the die frame; a particle at x queries it at x - D(t).
   Each rank indexes only the triangles near its particles (all ranks hold the mesh for
   the die-fill map and the VTP output).
------------------------------------------------------------------------- */

#include "fix_tlsph_die.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_tlsph_state.h"
#include "fix_tlsph_symmetry.h"
#include "pair_tlsph.h"
#include "tlsph_args.h"
#include "tlsph_contact.h"
#include "tlsph_vtp.h"
#include "tlsph_kernel.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mpi.h>
#include <stdexcept>

using namespace LAMMPS_NS;
using namespace FixConst;
using TLSPH::Vec3;
using TLSPH::hertz_energy;
using TLSPH::hertz_force;
using TLSPH::hertz_stiffness;

static constexpr int RESTART_VERSION = 3;
static constexpr double W2_MAX = 3.0;    // largest sum of squared surface-load weights
// the surface load's reach over R, phi(s) = s up to s = 1, then rounded (C1, quadratic)
// to REACH_MAX over s 1 .. 1 + TOP_SPAN, so that the contact search has a bound
static constexpr double TOP_SPAN = 0.5;
static constexpr double REACH_MAX = 1.0 + 0.5 * TOP_SPAN;    // 1.25

// phi(s) and phi'(s)
static double reach(double s, double &dphi)
{
  if (s <= 1.0) {
    dphi = 1.0;
    return s;
  }
  if (s < 1.0 + TOP_SPAN) {
    dphi = 1.0 - (s - 1.0) / TOP_SPAN;
    return s - (s - 1.0) * (s - 1.0) / (2.0 * TOP_SPAN);
  }
  dphi = 0.0;
  return REACH_MAX;
}

FixTLSPHDie::FixTLSPHDie(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), motion(Motion::NONE), stroke(0.0), Ec(0.0), Hp(1.0),
    radius(0.0), damping(0.0), mu(0.0), mfactor(0.0), kshear(0.0), state(nullptr),
    surface_load(false), aspect(2.0), pair(nullptr),
    peratom(nullptr), out(nullptr), face_steps(0), vtp_every(0), ncontact(0.0), maxpen(0.0), work(0.0),
    econtact(0.0), estored(0.0), efriction(0.0), reduced(0), fill_reduced(0)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix tlsph/die", error);
  file = arg[3];
  disp = vel = vcmd = step_disp = Vec3::Zero();
  for (int k = 0; k < 3; k++) fsum[k] = fsum_prev[k] = 0.0;
  for (double &g : global) g = 0.0;

  parse_keywords(narg, arg);

  restart_global = 1;
  restart_peratom = 1;
  comm_reverse = 3;
  vector_flag = 1;
  size_vector = NGLOBAL;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = NOUT;
  peratom_freq = 1;
  maxexchange = NCOL;
  if (vtp_every > 0) nevery = vtp_every;

  FixTLSPHDie::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixTLSPHDie::~FixTLSPHDie()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(peratom);
  memory->destroy(out);
}

/* ----------------------------------------------------------------------
   fix ID group tlsph/die file.stl stiffness Ec [keyword value ...]
------------------------------------------------------------------------- */

void FixTLSPHDie::parse_keywords(int narg, char **arg)
{
  double scale = 1.0, angle = 0.0;
  Vec3 axis(0.0, 0.0, 1.0), shift = Vec3::Zero();
  auto need = [&](int iarg, int n, const char *key) {
    if (iarg + n >= narg)
      utils::missing_cmd_args(FLERR, std::string("fix tlsph/die ") + key, error);
  };
  int iarg = 4;
  // the value at k of the keyword at iarg
  auto num = [&](int k) { return TLSPH::arg_number(lmp, "fix tlsph/die", arg[iarg], arg[k]); };
  auto positive = [&](double value, const char *key) {
    if (!(value > 0.0)) error->all(FLERR, "Fix tlsph/die {} must be > 0, got {}", key, value);
    return value;
  };
  auto nonneg = [&](double value, const char *key) {
    if (!(value >= 0.0)) error->all(FLERR, "Fix tlsph/die {} must be >= 0, got {}", key, value);
    return value;
  };

  TLSPH::KeywordSet given(lmp, "Fix tlsph/die");
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key != "velocity" && key != "move") given.once(key == "offset" ? "translate" : key);
    if (key == "scale") {
      need(iarg, 1, "scale");
      scale = positive(num(iarg + 1), "scale");
      iarg += 2;
    } else if (key == "rotate") {
      need(iarg, 4, "rotate");
      axis = Vec3(num(iarg + 1), num(iarg + 2), num(iarg + 3));
      angle = num(iarg + 4);
      if (!(axis.norm() > 0.0)) error->all(FLERR, "Fix tlsph/die rotate axis must be nonzero");
      iarg += 5;
    } else if (key == "translate" || key == "offset") {
      need(iarg, 3, key.c_str());
      shift = Vec3(num(iarg + 1), num(iarg + 2), num(iarg + 3));
      iarg += 4;
    } else if (key == "velocity" || key == "move") {
      need(iarg, 3, key.c_str());
      if (motion != Motion::NONE)
        error->all(FLERR, "Fix tlsph/die: give only one of velocity and move");
      motion = key == "velocity" ? Motion::VELOCITY : Motion::MOVE;
      for (int k = 0; k < 3; k++) parse_component(key, arg[iarg + 1 + k], comp[k]);
      iarg += 4;
    } else if (key == "stroke") {
      need(iarg, 1, "stroke");
      stroke = positive(num(iarg + 1), "stroke");
      iarg += 2;
    } else if (key == "stiffness") {
      need(iarg, 1, "stiffness");
      Ec = positive(num(iarg + 1), "stiffness");
      iarg += 2;
    } else if (key == "hertz") {
      need(iarg, 1, "hertz");
      Hp = positive(num(iarg + 1), "hertz");
      iarg += 2;
    } else if (key == "radius") {
      need(iarg, 1, "radius");
      radius = positive(num(iarg + 1), "radius");
      iarg += 2;
    } else if (key == "damping") {
      need(iarg, 1, "damping");
      damping = nonneg(num(iarg + 1), "damping");
      iarg += 2;
    } else if (key == "friction") {
      need(iarg, 1, "friction");
      mu = nonneg(num(iarg + 1), "friction");
      iarg += 2;
    } else if (key == "friction_factor") {
      need(iarg, 1, "friction_factor");
      mfactor = nonneg(num(iarg + 1), "friction_factor");
      if (mfactor > 1.0) error->all(FLERR, "Fix tlsph/die friction_factor must be <= 1, got {}", mfactor);
      iarg += 2;
    } else if (key == "shear_yield") {
      need(iarg, 1, "shear_yield");
      kshear = positive(num(iarg + 1), "shear_yield");
      iarg += 2;
    } else if (key == "surface" || key == "oriented") {
      need(iarg, 1, key.c_str());
      const std::string word = arg[iarg + 1];
      if (word != "yes" && word != "no")
        error->all(FLERR, "Fix tlsph/die {} must be yes or no, got '{}'", key, word);
      (key == "surface" ? surface_load : oriented) = word == "yes";
      iarg += 2;
    } else if (key == "aspect") {
      need(iarg, 1, "aspect");
      const std::string word = arg[iarg + 1];
      aspect = word == "none" ? 0.0 : num(iarg + 1);
      if (word != "none" && !(aspect >= 1.0))
        error->all(FLERR, "Fix tlsph/die aspect must be >= 1 or none, got {}", word);
      iarg += 2;
    } else if (key == "vtp") {
      need(iarg, 2, "vtp");
      const bigint every = TLSPH::arg_integer(lmp, "fix tlsph/die", "vtp", arg[iarg + 1]);
      if (every <= 0 || every > MAXSMALLINT)
        error->all(FLERR, "Fix tlsph/die vtp interval must be > 0");
      vtp_every = every;
      vtp_prefix = arg[iarg + 2];
      iarg += 3;
    } else
      error->all(FLERR,
                 "Unknown fix tlsph/die keyword '{}'; expected scale, rotate, translate, "
                 "velocity, move, stroke, stiffness, hertz, radius, damping, friction, "
                 "friction_factor, shear_yield, surface, aspect, oriented or vtp",
                 key);
  }
  if (Ec <= 0.0) error->all(FLERR, "Fix tlsph/die needs the contact stiffness: stiffness E_c");
  if (mfactor > 0.0 && kshear <= 0.0)
    error->all(FLERR, "Fix tlsph/die friction_factor needs the shear yield stress: shear_yield k "
                      "(k = sigma_y / sqrt(3))");
  load_mesh(scale, axis, angle, shift);
}

void FixTLSPHDie::parse_component(const std::string &key, const char *word, Component &c)
{
  if (strncmp(word, "v_", 2) == 0)
    c.var = word + 2;
  else
    c.value = TLSPH::arg_number(lmp, "fix tlsph/die", key, word);
}

// rank 0 reads the file; every rank gets the mesh, placed: x = R(axis, angle) (scale X) + shift
void FixTLSPHDie::load_mesh(double scale, const Vec3 &axis, double angle, const Vec3 &shift)
{
  TLSPH::Mesh mesh;
  std::string msg;
  if (comm->me == 0) {
    try {
      mesh = TLSPH::read_stl(file);
    } catch (std::exception &e) {
      msg = e.what();
    }
  }
  int len = msg.size();
  MPI_Bcast(&len, 1, MPI_INT, 0, world);
  if (len > 0) {
    msg.resize(len);
    MPI_Bcast(&msg[0], len, MPI_CHAR, 0, world);
    error->all(FLERR, "Fix tlsph/die: {}", msg);
  }
  int sizes[4] = {(int) mesh.vertices.size(), (int) mesh.faces.size(), mesh.ndegenerate,
                  (int) mesh.binary};
  MPI_Bcast(sizes, 4, MPI_INT, 0, world);
  mesh.vertices.resize(sizes[0]);
  mesh.faces.resize(sizes[1]);
  mesh.ndegenerate = sizes[2];
  mesh.binary = sizes[3];
  MPI_Bcast(mesh.vertices.data(), 3 * sizes[0], MPI_DOUBLE, 0, world);
  MPI_Bcast(mesh.faces.data(), 3 * sizes[1], MPI_INT, 0, world);

  surface.place(std::move(mesh), scale, axis, angle, shift);
  if (!std::isfinite(surface.area()) || !surface.lower().allFinite() ||
      !surface.upper().allFinite())
    error->all(FLERR,
               "Fix tlsph/die {}: '{}' placed with scale {}, rotate and translate has "
               "coordinates or an area that overflow (area {}); check scale and translate",
               id, file, scale, surface.area());
  const int flipped = surface_load || oriented ? surface.analyse(surface_load, oriented) : 0;
  if (oriented && flipped > 0)
    error->all(FLERR,
               "Fix tlsph/die {}: oriented yes needs facets wound one way (their normals out "
               "of the die), but {} shared edges of '{}' join facets wound against each other",
               id, flipped, file);
  const int nf = surface.mesh().faces.size();
  face_fn.assign(nf, 0.0);
  face_touched.assign(nf, 0.0);
  face_pen.assign(nf, 0.0);

  if (comm->me == 0) {
    const Vec3 lo = surface.lower(), hi = surface.upper();
    utils::logmesg(lmp,
                   "fix tlsph/die {}: '{}' ({} STL), {} faces, {} vertices, area {:.6g}, "
                   "placed box ({:.6g} {:.6g} {:.6g}) - ({:.6g} {:.6g} {:.6g})\n",
                   id, file, sizes[3] ? "binary" : "ASCII", nf, sizes[0], surface.area(),
                   lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
    if (sizes[2] > 0)
      error->warning(FLERR, "Fix tlsph/die {}: {} degenerate facets in '{}' skipped", id,
                     sizes[2], file);
  }
}

/* ---------------------------------------------------------------------- */

int FixTLSPHDie::setmask()
{
  int mask = POST_FORCE;
  if (vtp_every > 0) mask |= END_OF_STEP;
  return mask;
}

void FixTLSPHDie::init()
{
  if (domain->dimension != 3) error->all(FLERR, "Fix tlsph/die requires a 3d simulation");
  for (auto &c : comp) {
    if (c.var.empty()) continue;
    c.ivar = input->variable->find(c.var.c_str());
    if (c.ivar < 0) error->all(FLERR, "Fix tlsph/die: variable '{}' does not exist", c.var);
    if (!input->variable->equalstyle(c.ivar))
      error->all(FLERR, "Fix tlsph/die: variable '{}' is not equal-style", c.var);
  }
  state = nullptr;
  pair = surface_load ? PairTLSPH::find(lmp, "Fix tlsph/die surface yes") : nullptr;
  if (radius <= 0.0 || mfactor > 0.0 || surface_load) {
    auto fixes = modify->get_fix_by_style("^tlsph/state$");
    if (fixes.size() != 1)
      error->all(FLERR, "Fix tlsph/die takes the particle spacing from fix tlsph/state: define "
                        "one, or give radius (and no friction_factor or surface)");
    state = dynamic_cast<FixTLSPHState *>(fixes[0]);
  }
  // the cell C is one per particle: dies that limit it must limit it alike
  if (surface_load)
    for (auto *f : modify->get_fix_by_style("^tlsph/die$")) {
      auto *die = dynamic_cast<FixTLSPHDie *>(f);
      if (die && die->surface_load && die->aspect != aspect)
        error->all(FLERR, "Fix tlsph/die {}: aspect {} differs from fix {}'s {}; the dies with "
                   "surface yes share the particles' cells and must use the same aspect",
                   id, aspect, die->id, die->aspect);
    }
}

void FixTLSPHDie::setup(int vflag)
{
  if (motion == Motion::MOVE) disp = eval_components();
  if (motion == Motion::VELOCITY) vcmd = eval_components();
  step_disp = Vec3::Zero();
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   die motion over the step that ends now (time t + dt): D from the position variables,
   or D += dt (V(t) + V(t + dt)) / 2; then |D| <= stroke. vel = change of D / dt.
------------------------------------------------------------------------- */

Vec3 FixTLSPHDie::eval_components()
{
  modify->clearstep_compute();
  Vec3 out;
  for (int k = 0; k < 3; k++)
    out[k] = comp[k].ivar >= 0 ? input->variable->compute_equal(comp[k].ivar) : comp[k].value;
  modify->addstep_compute(update->ntimestep + 1);
  return out;
}

void FixTLSPHDie::advance_motion()
{
  if (motion == Motion::NONE) return;
  const double dt = update->dt;
  Vec3 target;
  if (motion == Motion::MOVE) {
    target = eval_components();
  } else {
    const Vec3 vnew = eval_components();
    target = disp + (0.5 * dt) * (vcmd + vnew);
    vcmd = vnew;
  }
  if (stroke > 0.0 && target.norm() > stroke) {
    target *= stroke / target.norm();
    if ((target - disp).norm() <= 1.0e-12 * stroke) target = disp;    // dwell at the stroke
  }
  step_disp = target - disp;
  disp = target;
  vel = step_disp / dt;
}

/* ---------------------------------------------------------------------- */

double FixTLSPHDie::contact_radius(int i) const
{
  if (radius > 0.0) return Hp * radius;
  double vol = state->state[i][FixTLSPHState::VOL0];
  if (vol <= 0.0) vol = state->state[i][FixTLSPHState::VOLINIT];
  if (vol <= 0.0)
    error->one(FLERR, "Fix tlsph/die: atom {} has no reference volume yet; give radius",
               atom->tag[i]);
  return Hp * 0.5 * TLSPH::spacing(vol, domain->dimension);
}

// contact distances of this step's particles; (re)select this rank's triangles when its
// particles (die frame) leave the indexed box
void FixTLSPHDie::update_index()
{
  double **x = atom->x;
  Vec3 lo = Vec3::Constant(1.0e300), hi = Vec3::Constant(-1.0e300);
  double rmax = 0.0;
  rad.resize(atom->nlocal);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    rad[i] = contact_radius(i);
    const double r = surface_load ? REACH_MAX * rad[i] : rad[i];    // the search distance
    const Vec3 p = Vec3(x[i][0], x[i][1], x[i][2]) - disp;
    if (!p.allFinite()) continue;    // a diverged particle finds no contact either
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
    rmax = std::max(rmax, r);
  }
  if (rmax == 0.0) return;
  surface.cover(lo, hi, Vec3::Constant(4.0 * rmax + neighbor->skin));
}

// contact force on owned particle i: normal law per face, friction on the resultant
void FixTLSPHDie::contact(int i)
{
  double *pa = peratom[i];
  const double R = rad[i];
  const Vec3 p = Vec3(atom->x[i][0], atom->x[i][1], atom->x[i][2]) - disp;
  accepted.clear();
  if (p.allFinite()) surface.find_contacts(p, surface_load ? REACH_MAX * R : R, cand, accepted);
  TLSPH::Mat3 F, C;
  const bool spread = pair && !accepted.empty() && pair->deformation(i, F);
  if (spread) C = cell_shape(i, F, accepted.front().nf);    // accepted: nearest first
  const double m = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
  const Vec3 vi(atom->v[i][0], atom->v[i][1], atom->v[i][2]);
  const bool tally = !update->setupflag;
  Vec3 vsurf = vi;    // velocity of the nearest contact's point (friction)
  Vec3 Fn = Vec3::Zero(), Fturn = Vec3::Zero(), turn = Vec3::Zero();
  double kn_sum = 0.0;
  bool touching = false;
  for (const Contact &c : accepted) {
    double delta = R - c.gap;
    Vec3 vrel = vi - vel;
    double vn = vrel.dot(c.n);    // rate of the overlap, -d delta/dt
    if (spread) {    // the surface point: delta, its velocity, the weights of its force
      // the particle's half thickness across the face, a = R phi(s), s^2 = n_f . S n_f
      // (S = F C F^T: its cell now; phi(s) = s up to s = 1, then rounded to REACH_MAX),
      // and the offset d (since the last reset) to that point, d = -(a/s^2) C F^T n_f:
      // delta = a - dist, a function of the positions whose gradient gives the forces
      // below (on partner j f kappa w_j n_f, on i the rest: the weights blended by kappa)
      const Vec3 FTn = F.transpose() * c.nf, CFTn = C * FTn;
      const double s = std::sqrt(FTn.dot(CFTn));
      double dphi;
      const double phi = reach(s, dphi), a = R * phi;
      delta = a - c.gap;
      if (!(delta > 0.0)) continue;
      const Vec3 d = (-a / (s * s)) * CFTn;    // n_f . F d = -a
      const double kappa = s * dphi / phi;
      pair->extrapolation_weights(i, d, wts);
      blend_weights(wts, kappa);
      limit_weights(wts);
      const Vec3 vs = point_velocity(wts);
      // n_f turns as the centre moves over a curved die: da/dx_i = -kappa J^T F d,
      // J = dn_f/dx_i (nothing where the reach no longer changes, kappa = 0)
      turn = kappa > 0.0 ? Vec3(kappa * (surface.normal_gradient(c).transpose() * (F * d)))
                         : Vec3::Zero();
      vn += c.nf.dot(vs - vi) + turn.dot(vi - vel);
      vrel = vs - vel;
    } else if (!(delta > 0.0))
      continue;    // a candidate of the surface load's longer search
    // a face that partly duplicates a nearer one carries its share (find_contacts)
    const double kn = c.weight * hertz_stiffness(Ec, R, delta);
    const double f = c.weight * hertz_force(Ec, R, delta, damping, m, vn);
    if (!touching) {    // the nearest contact carries the friction
      vsurf = vrel + vel;
      if (spread) wfirst = wts;
    }
    touching = true;
    Fn += f * c.n;
    if (spread) {
      apply(wts, f * c.nf);
      for (int k = 0; k < 3; k++) fload[3 * i + k] += f * (c.n[k] - c.nf[k] + turn[k]);
      Fturn += f * turn;
    }
    kn_sum += kn;
    estored += c.weight * hertz_energy(Ec, R, delta);
    if (tally) face_fn[c.face] += f;
    face_pen[c.face] = std::max(face_pen[c.face], delta);
    maxpen = std::max(maxpen, delta);
  }
  if (!touching) {
    for (int k = 0; k < FAPPLIED; k++) pa[k] = 0.0;
    return;
  }
  // the die map counts every face within the contact distance as touched, not only the
  // accepted contact planes: a particle covers about l0 x l0 of a finely meshed surface
  for (const Contact &c : cand)
    if (c.gap < R) face_touched[c.face] = 1.0;
  const Vec3 Ft = friction(pa + HIST, Fn, kn_sum, vsurf - vel, m, i);
  const Vec3 Fc = Fn + Ft + Fturn;
  if (spread)
    apply(wfirst, Ft);
  else
    for (int k = 0; k < 3; k++) atom->f[i][k] += Fc[k];
  for (int k = 0; k < 3; k++) {
    pa[FX + k] = Fc[k];
    fsum[k] += Fc[k];
  }
  pa[FLAG] = 1.0;
  ncontact += 1.0;
}

/* ----------------------------------------------------------------------
   the particle's cell C in the frame of its last reset (fix tlsph/state SHAPE; the
   resets push it forward, C <- F C F^T), its current shape S = F C F^T. With the aspect
   limit, S's principal half-axes are kept within that ratio (limit_aspect: axes kept,
   the thickness across the nearest contact's normal n kept, so the stored contact
   energy does not change) and C is stored back. In large shear the cumulative F
   stretches the initial sphere into a needle whose thickness changes fast with the
   direction, while the particles' arrangement, rebuilt at every reset, stays close to a
   lattice; the limit keeps the reach from following the needle round a curved die.
------------------------------------------------------------------------- */

TLSPH::Mat3 FixTLSPHDie::cell_shape(int i, const TLSPH::Mat3 &F, const Vec3 &n)
{
  double *col = &state->state[i][FixTLSPHState::SHAPE];
  const TLSPH::Mat3 C = TLSPH::sym_from6(col);
  if (aspect == 0.0) return C;
  const TLSPH::Mat3 S = F * C * F.transpose(), Sl = TLSPH::limit_aspect(S, aspect, n);
  if (Sl == S) return C;
  const TLSPH::Mat3 Finv = F.inverse(), Cl = Finv * Sl * Finv.transpose();
  TLSPH::sym_to6(Cl, col);
  return Cl;
}

// w <- kappa w + (1 - kappa) e_i: the share 1 - kappa of the load moves to the centre
void FixTLSPHDie::blend_weights(std::vector<std::pair<int, double>> &w, double kappa) const
{
  if (kappa == 1.0) return;
  for (size_t k = 1; k < w.size(); k++) w[k].second *= kappa;
  w[0].second = 1.0 - kappa * (1.0 - w[0].second);
}

/* ----------------------------------------------------------------------
   the contact point's effective mass is m / sum w_j^2 (equal masses): 1 / 2.33 of the
   particle's on a flat face of a cubic lattice, far less where a particle's
   neighbourhood is one-sided (a billet edge), where the contact would then ring faster
   than the time step resolves. Above W2_MAX the weights are blended with the particle's
   own, w <- lambda w + (1 - lambda) e_i (the point moves towards the centre; the weights
   still sum to 1), lambda the largest value with sum w^2 <= W2_MAX.
------------------------------------------------------------------------- */

void FixTLSPHDie::limit_weights(std::vector<std::pair<int, double>> &w) const
{
  double others = 0.0;    // sum of the partners' w_j^2
  for (size_t k = 1; k < w.size(); k++) others += w[k].second * w[k].second;
  const double b = w[0].second - 1.0;
  if (others + w[0].second * w[0].second <= W2_MAX) return;
  // (1 + lambda b)^2 + lambda^2 others = W2_MAX
  const double qa = others + b * b;
  const double lambda = (-b + std::sqrt(b * b + qa * (W2_MAX - 1.0))) / qa;
  for (size_t k = 1; k < w.size(); k++) w[k].second *= lambda;
  w[0].second = 1.0 + lambda * b;
}

// force Fk at a particle's surface point, spread with the extrapolation weights
void FixTLSPHDie::apply(const std::vector<std::pair<int, double>> &w, const Vec3 &Fk)
{
  for (const auto &[j, wj] : w)
    for (int k = 0; k < 3; k++) fload[3 * j + k] += wj * Fk[k];
}

Vec3 FixTLSPHDie::point_velocity(const std::vector<std::pair<int, double>> &w) const
{
  Vec3 v = Vec3::Zero();
  for (const auto &[j, wj] : w) v += wj * Vec3(atom->v[j][0], atom->v[j][1], atom->v[j][2]);
  return v;
}

/* ----------------------------------------------------------------------
   friction: tangential force h (history) rotated into the tangent plane of the normal
   resultant, incremented by -k_t v_t dt and capped at min(mu |Fn|, m_f k A) (slip);
   while it sticks a viscous part -2 zeta sqrt(m k_t) v_t is added (capped too).
   The history and the friction work -f_t . v_t dt move only in real time steps, not in
   a run's setup.
------------------------------------------------------------------------- */

Vec3 FixTLSPHDie::friction(double *hist, const Vec3 &Fn, double kt, const Vec3 &vrel,
                           double m, int i)
{
  const double fn = Fn.norm();
  if ((mu == 0.0 && mfactor == 0.0) || fn == 0.0) {
    hist[0] = hist[1] = hist[2] = 0.0;
    return Vec3::Zero();
  }
  const Vec3 n = Fn / fn;
  Vec3 h(hist[0], hist[1], hist[2]);
  const double hnorm = h.norm();
  h -= h.dot(n) * n;
  if (h.norm() > 0.0) h *= hnorm / h.norm();
  const Vec3 vt = vrel - vrel.dot(n) * n;
  const bool advance = !update->setupflag;
  if (advance) h -= (kt * update->dt) * vt;

  double cap = mu > 0.0 ? mu * fn : 1.0e300;
  if (mfactor > 0.0) {
    const double area = std::pow(state->state[i][FixTLSPHState::VOL0], 2.0 / 3.0);
    cap = std::min(cap, mfactor * kshear * area);
  }
  Vec3 ft;
  if (h.norm() > cap) {
    h *= cap / h.norm();    // slip
    ft = h;
  } else {
    ft = h - (2.0 * damping * std::sqrt(m * kt)) * vt;
    if (ft.norm() > cap) ft *= cap / ft.norm();
  }
  if (advance) {
    for (int k = 0; k < 3; k++) hist[k] = h[k];
    efriction -= ft.dot(vt) * update->dt;    // work the friction force takes from the particle
  }
  return ft;
}

/* ---------------------------------------------------------------------- */

void FixTLSPHDie::post_force(int /*vflag*/)
{
  if (!update->setupflag) advance_motion();
  update_index();
  for (double &s : fsum) s = 0.0;
  ncontact = maxpen = estored = 0.0;
  const bool keep = update->setupflag && prev_read;
  if (pair) fload.assign(3 * (atom->nlocal + atom->nghost), 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) {
      for (int k = 0; k < FAPPLIED; k++) peratom[i][k] = 0.0;
      continue;
    }
    const double fold[3] = {peratom[i][FX], peratom[i][FX + 1], peratom[i][FX + 2]};
    contact(i);
    if (keep)    // the restart's forces are those the first step pairs with its own
      for (int k = 0; k < 3; k++) peratom[i][FX + k] = fold[k];
    // the die's work on the particles over the step, (F_n + F_n+1)/2 . dD
    if (!update->setupflag)
      for (int k = 0; k < 3; k++) econtact += 0.5 * (fold[k] + peratom[i][FX + k]) * step_disp[k];
  }
  if (pair) {    // surface loads: the ghosts' shares to their owners, then onto f
    tlsph_reverse_comm(comm, state->mirror, this, FixTLSPHSymmetry::VECTORS);
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < 3; k++) atom->f[i][k] += fload[3 * i + k];
  }
  tally_contact_energy(keep);
  for (int i = 0; i < atom->nlocal; i++) memcpy(out[i], peratom[i] + FX, NOUT * sizeof(double));
  // work the die does on the particles over the step (trapezoid in the force)
  for (int k = 0; k < 3; k++) {
    work += 0.5 * (fsum[k] + fsum_prev[k]) * step_disp[k];
    if (!(update->setupflag && prev_read)) fsum_prev[k] = fsum[k];
  }
  step_disp = Vec3::Zero();
  if (!update->setupflag) face_steps++;
  if (!update->setupflag) prev_read = 0;
  reduced = fill_reduced = 0;
}

// energy the contact takes up over the step: the die's work on the particles (tallied in
// post_force) minus the work of the forces it put on them, (f_n + f_n+1)/2 . dt v(n+1/2)
// on every atom (with surface loads the partners carry shares of a particle's load)
void FixTLSPHDie::tally_contact_energy(bool keep)
{
  const double dt = update->dt;
  double **v = atom->v;
  for (int i = 0; i < atom->nlocal; i++) {
    double *fa = peratom[i] + FAPPLIED;
    const double *fnew = pair ? &fload[3 * i] : peratom[i] + FX;
    if (!update->setupflag)
      for (int k = 0; k < 3; k++) econtact -= 0.5 * dt * (fa[k] + fnew[k]) * v[i][k];
    if (!keep)    // after a restart the first step pairs the stored forces with its own
      for (int k = 0; k < 3; k++) fa[k] = fnew[k];
  }
}

void FixTLSPHDie::end_of_step()
{
  write_vtp();
}

/* ----------------------------------------------------------------------
   global vector: 1-3 reaction force on the die (= minus the contact forces on the
   particles), 4-6 die displacement, 7-9 die velocity, 10 work done by the die on the
   particles, 11 particles in contact, 12 die-fill fraction, 13 max penetration,
   14 energy taken up by the contact so far (10 minus the contact forces' work on the
   particles), 15 elastic energy stored in the contact now, 16 friction work so far;
   14 - 15 - 16 is the energy the normal damping has dissipated
------------------------------------------------------------------------- */

void FixTLSPHDie::reduce_tallies()
{
  double loc[8] = {fsum[0], fsum[1], fsum[2], ncontact, work, econtact, estored, efriction},
         all[8];
  MPI_Allreduce(loc, all, 8, MPI_DOUBLE, MPI_SUM, world);
  for (int k = 0; k < 3; k++) global[REACTION + k] = -all[k];
  global[NCONTACT] = all[3];
  global[WORK] = all[4];
  global[ECONTACT] = all[5];
  global[ESTORED] = all[6];
  global[EFRICTION] = all[7];
  MPI_Allreduce(&maxpen, &global[MAXPEN], 1, MPI_DOUBLE, MPI_MAX, world);
  reduced = 1;
}

double FixTLSPHDie::fill_fraction()
{
  std::vector<double> touched(face_touched.size());
  MPI_Allreduce(face_touched.data(), touched.data(), touched.size(), MPI_DOUBLE, MPI_MAX, world);
  double a = 0.0;
  for (size_t f = 0; f < touched.size(); f++) a += touched[f] * surface.face_area(f);
  fill_reduced = 1;
  return a / surface.area();
}

double FixTLSPHDie::compute_vector(int n)
{
  if (n >= DISP && n < DISP + 3) return disp[n - DISP];
  if (n >= VEL && n < VEL + 3) return vel[n - VEL];
  if (n == FILL) {
    if (!fill_reduced) global[FILL] = fill_fraction();
    return global[FILL];
  }
  if (!reduced) reduce_tallies();
  return global[n];
}

/* ----------------------------------------------------------------------
   VTP die-surface map: the die at its current position, per face the contact pressure
   (normal force averaged over the steps since the last map, per face area), whether the
   face was ever touched, and its largest penetration so far
------------------------------------------------------------------------- */

void FixTLSPHDie::write_vtp()
{
  const int nf = surface.mesh().faces.size();
  std::vector<double> fn(nf), touched(nf), pen(nf);
  MPI_Reduce(face_fn.data(), fn.data(), nf, MPI_DOUBLE, MPI_SUM, 0, world);
  MPI_Reduce(face_touched.data(), touched.data(), nf, MPI_DOUBLE, MPI_MAX, 0, world);
  MPI_Reduce(face_pen.data(), pen.data(), nf, MPI_DOUBLE, MPI_MAX, 0, world);
  const int steps = std::max(face_steps, 1);
  std::fill(face_fn.begin(), face_fn.end(), 0.0);
  face_steps = 0;
  if (comm->me != 0) return;

  for (int f = 0; f < nf; f++) {
    fn[f] /= steps * surface.face_area(f);    // the pressure
    touched[f] = touched[f] > 0.0 ? 1.0 : 0.0;
  }
  const std::string name = fmt::format("{}.{}.vtp", vtp_prefix, update->ntimestep);
  if (!TLSPH::write_vtp(name, surface.mesh(), disp,
                        {{"Pressure", false, &fn}, {"Contact", true, &touched},
                         {"MaxPenetration", false, &pen}}))
    error->one(FLERR, "Fix tlsph/die: cannot write VTP file '{}': {}", name, utils::getsyserror());
}

/* ---------------------------------------------------------------------- */

void FixTLSPHDie::grow_arrays(int nmax)
{
  memory->grow(peratom, nmax, NCOL, "tlsph/die:peratom");
  memory->grow(out, nmax, NOUT, "tlsph/die:out");
  array_atom = out;
}

void FixTLSPHDie::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(peratom[j], peratom[i], NCOL * sizeof(double));
  memcpy(out[j], out[i], NOUT * sizeof(double));
}

void FixTLSPHDie::set_arrays(int i)
{
  for (int k = 0; k < NCOL; k++) peratom[i][k] = 0.0;
  for (int k = 0; k < NOUT; k++) out[i][k] = 0.0;
}

int FixTLSPHDie::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NCOL; k++) buf[k] = peratom[i][k];
  return NCOL;
}

int FixTLSPHDie::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NCOL; k++) peratom[nlocal][k] = buf[k];
  return NCOL;
}

/* ----------------------------------------------------------------------
   restart: global record = version, face count, D, V, commanded V, work, then per face
   touched flag and max penetration, the last total force, the contact energy and the
   friction work; per-atom record = length, then the NCOL columns
------------------------------------------------------------------------- */

void FixTLSPHDie::write_restart(FILE *fp)
{
  const int nf = surface.mesh().faces.size();
  std::vector<double> list(17 + 2 * nf);
  MPI_Allreduce(&work, &list[11], 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(face_touched.data(), &list[12], nf, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(face_pen.data(), &list[12 + nf], nf, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(fsum_prev, &list[12 + 2 * nf], 3, MPI_DOUBLE, MPI_SUM, world);
  double en[2] = {econtact, efriction};
  MPI_Allreduce(en, &list[15 + 2 * nf], 2, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  list[0] = RESTART_VERSION;
  list[1] = nf;
  for (int k = 0; k < 3; k++) {
    list[2 + k] = disp[k];
    list[5 + k] = vel[k];
    list[8 + k] = vcmd[k];
  }
  const int size = list.size() * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list.data(), sizeof(double), list.size(), fp);
}

void FixTLSPHDie::restart(char *buf)
{
  const auto *list = (double *) buf;
  const int nf = surface.mesh().faces.size();
  if (static_cast<int>(list[0]) != RESTART_VERSION)
    error->all(FLERR, "Fix tlsph/die: restart record version {}, this plugin reads {}",
               static_cast<int>(list[0]), RESTART_VERSION);
  if (static_cast<int>(list[1]) != nf)
    error->all(FLERR, "Fix tlsph/die {}: restart file has a die with {} faces, '{}' has {}", id,
               static_cast<int>(list[1]), file, nf);
  for (int k = 0; k < 3; k++) {
    disp[k] = list[2 + k];
    vel[k] = list[5 + k];
    vcmd[k] = list[8 + k];
  }
  work = comm->me == 0 ? list[11] : 0.0;
  for (int f = 0; f < nf; f++) {
    face_touched[f] = list[12 + f];
    face_pen[f] = list[12 + nf + f];
  }
  for (int k = 0; k < 3; k++) fsum_prev[k] = comm->me == 0 ? list[12 + 2 * nf + k] : 0.0;
  econtact = comm->me == 0 ? list[15 + 2 * nf] : 0.0;
  efriction = comm->me == 0 ? list[16 + 2 * nf] : 0.0;
  prev_read = 1;
}

int FixTLSPHDie::pack_restart(int i, double *buf)
{
  buf[0] = NCOL + 1;
  for (int k = 0; k < NCOL; k++) buf[k + 1] = peratom[i][k];
  return NCOL + 1;
}

void FixTLSPHDie::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  // a record of an older plugin lacks the applied force: the contact force stands in
  const int ncol = std::min(static_cast<int>(extra[nlocal][m]) - 1, static_cast<int>(NCOL));
  m++;
  for (int k = 0; k < ncol; k++) peratom[nlocal][k] = extra[nlocal][m++];
  for (int k = ncol; k < NCOL; k++) peratom[nlocal][k] = peratom[nlocal][k - FAPPLIED];
}

int FixTLSPHDie::size_restart(int /*nlocal*/)
{
  return NCOL + 1;
}

int FixTLSPHDie::maxsize_restart()
{
  return NCOL + 1;
}

int FixTLSPHDie::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < 3; k++) buf[m++] = fload[3 * i + k];
  return m;
}

void FixTLSPHDie::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) fload[3 * list[i] + k] += buf[m++];
}

double FixTLSPHDie::memory_usage()
{
  double bytes = (double) atom->nmax * NCOL * sizeof(double);
  bytes += surface.memory_usage() + 3.0 * face_fn.size() * sizeof(double);
  bytes += (double) fload.capacity() * sizeof(double);
  bytes += (double) (wts.capacity() + wfirst.capacity()) * sizeof(wts[0]);
  return bytes;
}
