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
   instead of its centre: a = R phi(s), s = |F_c^T n_f| (n_f the die's normal at the
   contact point, smoothed over the facets, on a crease the closest-point direction;
   F_c = F_i F_r, F_r the F of the last reset), the half thickness across the face of
   the particle's initial sphere (phi(s) = s, rounded to at most 1.25 beyond s = 1);
   d = -(a / s^2) F_r F_c^T n_f, so that n_f . F_i d = -a;
   delta = a - d_k. With the weights w of that extrapolation, x_s = sum w_j x_j
   (sum w_j = 1), the force is the gradient of U(delta): f kappa w_j n_f on each partner
   j, f (n - kappa (1 - w_i) n_f) on i, kappa = s phi'(s) / phi(s) (a conservative load
   on a flat face). For a
   uniform stress these are the nodal forces of the discrete surface integral that pair
   tlsph's forces imply (on a flat face 1.5 on the first particle layer and -0.5 on the
   second): a homogeneous compression is then in equilibrium with the die, which a load
   on the first layer alone is not (that layer unloads elastically and sticks).
   Energy: the die does work W = sum (F_n + F_n+1)/2 . dD on the particles; the
   contact forces do sum (F_n + F_n+1)/2 . dx_i on them; the difference is the energy the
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
#include "pair_tlsph.h"
#include "tlsph_args.h"
#include "tlsph_contact.h"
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
static constexpr double COS_CREASE = 0.7071067811865476;    // cos 45 deg: an edge of the die
static constexpr double COS_SAME_FACE = 0.8660254037844387;    // cos 30 deg, see find_contacts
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
    Fix(lmp, narg, arg), area_total(0.0), motion(Motion::NONE), stroke(0.0), Ec(0.0), Hp(1.0),
    radius(0.0), damping(0.0), mu(0.0), mfactor(0.0), kshear(0.0), state(nullptr),
    surface_load(false), pair(nullptr),
    peratom(nullptr), face_steps(0), vtp_every(0), ncontact(0.0), maxpen(0.0), work(0.0),
    econtact(0.0), estored(0.0), efriction(0.0), reduced(0), fill_reduced(0)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix tlsph/die", error);
  file = arg[3];
  disp = vel = vcmd = step_disp = Vec3::Zero();
  for (int k = 0; k < 3; k++) fsum[k] = fsum_prev[k] = 0.0;
  for (double &g : global) g = 0.0;
  index_lo = Vec3::Constant(1.0e300);
  index_hi = Vec3::Constant(-1.0e300);

  parse_keywords(narg, arg);

  restart_global = 1;
  restart_peratom = 1;
  comm_reverse = 3;
  vector_flag = 1;
  size_vector = 16;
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

  while (iarg < narg) {
    const std::string key = arg[iarg];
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
    } else if (key == "surface") {
      need(iarg, 1, "surface");
      const std::string word = arg[iarg + 1];
      if (word != "yes" && word != "no")
        error->all(FLERR, "Fix tlsph/die surface must be yes or no, got '{}'", word);
      surface_load = word == "yes";
      iarg += 2;
    } else if (key == "oriented") {
      need(iarg, 1, "oriented");
      const std::string word = arg[iarg + 1];
      if (word != "yes" && word != "no")
        error->all(FLERR, "Fix tlsph/die oriented must be yes or no, got '{}'", word);
      oriented = word == "yes";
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
                 "friction_factor, shear_yield, surface, oriented or vtp",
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

  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(angle * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  for (Vec3 &v : mesh.vertices) v = rot * (scale * v) + shift;

  const int nf = mesh.faces.size();
  face_area.resize(nf);
  area_total = 0.0;
  Vec3 lo = mesh.vertices[0], hi = lo;
  for (const Vec3 &v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  for (int f = 0; f < nf; f++) {
    const auto &t = mesh.faces[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    face_area[f] = 0.5 * (b - a).cross(c - a).norm();
    area_total += face_area[f];
  }
  if (surface_load || oriented) analyse_mesh();
  face_fn.assign(nf, 0.0);
  face_touched.assign(nf, 0.0);
  face_pen.assign(nf, 0.0);

  if (comm->me == 0) {
    utils::logmesg(lmp,
                   "fix tlsph/die {}: '{}' ({} STL), {} faces, {} vertices, area {:.6g}, "
                   "placed box ({:.6g} {:.6g} {:.6g}) - ({:.6g} {:.6g} {:.6g})\n",
                   id, file, mesh.binary ? "binary" : "ASCII", nf, sizes[0], area_total, lo[0],
                   lo[1], lo[2], hi[0], hi[1], hi[2]);
    if (mesh.ndegenerate > 0)
      error->warning(FLERR, "Fix tlsph/die {}: {} degenerate facets in '{}' skipped", id,
                     mesh.ndegenerate, file);
  }
}

// the mesh's faces around each vertex and across each edge: face_normal (right-hand
// winding), and what surface yes and oriented yes need of them
void FixTLSPHDie::analyse_mesh()
{
  const int nf = mesh.faces.size();
  face_normal.resize(nf);
  std::vector<std::vector<int>> at_vertex(mesh.vertices.size());
  for (int f = 0; f < nf; f++) {
    const auto &t = mesh.faces[f];
    face_normal[f] = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                         .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                         .normalized();
    for (int k = 0; k < 3; k++) at_vertex[t[k]].push_back(f);
  }
  // across[f][k]: the face on the other side of the edge opposite corner k, -1 where the
  // edge has one face only or more than two (the mesh's boundary); flipped: faces that run
  // a shared edge the same way, i.e. are wound against each other
  std::vector<std::array<int, 3>> across(nf);
  int flipped = 0;
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      const int v1 = mesh.faces[f][(k + 1) % 3], v2 = mesh.faces[f][(k + 2) % 3];
      int other = -1, count = 0;
      for (int g : at_vertex[v1]) {
        if (g == f) continue;
        const auto &u = mesh.faces[g];
        for (int m = 0; m < 3; m++)
          if (u[m] == v2) {
            other = g;
            count++;
            if (u[(m + 2) % 3] == v1) flipped++;    // g also runs v1 -> v2
          }
      }
      across[f][k] = count == 1 ? other : -1;
    }
  if (surface_load) smooth_normals(at_vertex, across);
  if (oriented) {
    if (flipped > 0)
      error->all(FLERR,
                 "Fix tlsph/die {}: oriented yes needs facets wound one way (their normals "
                 "out of the die), but {} shared edges of '{}' join facets wound against "
                 "each other",
                 id, flipped / 2, file);
    side_normals(at_vertex, across);
  }
}

// corner normals of every face: at each vertex, the area-weighted mean of the normals of
// the faces there within CREASE of the face's own; and the creases: the edges whose faces
// are further apart (or that have one face only), and the corners on them (what surface
// yes interpolates, and where it takes the closest-point direction instead)
void FixTLSPHDie::smooth_normals(const std::vector<std::vector<int>> &at_vertex,
                                 const std::vector<std::array<int, 3>> &across)
{
  const int nf = mesh.faces.size();
  corner_normal.resize(nf);
  crease.assign(nf, 0);
  std::vector<char> on_crease(mesh.vertices.size(), 0);
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      Vec3 sum = Vec3::Zero();
      for (int g : at_vertex[mesh.faces[f][k]])
        if (face_normal[g].dot(face_normal[f]) > COS_CREASE) sum += face_area[g] * face_normal[g];
      corner_normal[f][k] = sum.normalized();
      const int g = across[f][k];
      if (g < 0 || face_normal[g].dot(face_normal[f]) <= COS_CREASE) {
        crease[f] |= 1 << k;
        on_crease[mesh.faces[f][(k + 1) % 3]] = on_crease[mesh.faces[f][(k + 2) % 3]] = 1;
      }
    }
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++)
      if (on_crease[mesh.faces[f][k]]) crease[f] |= 8 << k;
}

// the normals that tell the die's outside from its inside at a closest point (Baerentzen
// and Aanaes, IEEE TVCG 11, 2005): the face's own in its interior, the mean of the two
// faces' on an edge, the faces' angle-weighted mean at a vertex. Zero on the mesh's
// boundary, where the die has no inside.
void FixTLSPHDie::side_normals(const std::vector<std::vector<int>> &at_vertex,
                               const std::vector<std::array<int, 3>> &across)
{
  const int nf = mesh.faces.size(), nv = mesh.vertices.size();
  edge_side.resize(nf);
  vertex_side.assign(nv, Vec3::Zero());
  std::vector<char> boundary(nv, 0);
  for (int f = 0; f < nf; f++)
    for (int k = 0; k < 3; k++) {
      const int g = across[f][k];
      edge_side[f][k] = g < 0 ? Vec3::Zero() : Vec3(face_normal[f] + face_normal[g]);
      if (g < 0) boundary[mesh.faces[f][(k + 1) % 3]] = boundary[mesh.faces[f][(k + 2) % 3]] = 1;
    }
  for (int v = 0; v < nv; v++) {
    if (boundary[v]) continue;
    for (int f : at_vertex[v]) {
      const auto &t = mesh.faces[f];
      const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      const Vec3 e1 = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[v];
      const Vec3 e2 = mesh.vertices[t[(k + 2) % 3]] - mesh.vertices[v];
      vertex_side[v] += std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * face_normal[f];
    }
  }
}

// whether the point p, whose closest point on face f has the barycentric coordinates lam,
// lies inside the die (oriented yes; never on the mesh's boundary)
bool FixTLSPHDie::inside(int f, const double *lam, const Vec3 &d) const
{
  int nzero = 0, edge = 0, corner = 0;
  for (int k = 0; k < 3; k++)
    if (lam[k] == 0.0) {
      nzero++;
      edge = k;
    } else
      corner = k;
  const Vec3 &side = nzero == 0 ? face_normal[f]
      : nzero == 1              ? edge_side[f][edge]
                                : vertex_side[mesh.faces[f][corner]];
  return side.dot(d) < 0.0;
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
  if ((lo.array() >= index_lo.array()).all() && (hi.array() <= index_hi.array()).all()) return;

  const Vec3 margin = Vec3::Constant(4.0 * rmax + neighbor->skin);
  index_lo = lo - margin;
  index_hi = hi + margin;
  std::vector<TLSPH::TriangleIndex::Triangle> mine;
  for (int f = 0; f < (int) mesh.faces.size(); f++) {
    const auto &t = mesh.faces[f];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    if ((thi.array() >= index_lo.array()).all() && (tlo.array() <= index_hi.array()).all())
      mine.push_back({a, b, c, f});
  }
  index.build(std::move(mine));
}

/* ----------------------------------------------------------------------
   contacts of a particle at p (die frame) with contact distance R: every face closer
   than R, nearest first, except a face whose closest point is not in front of an
   already accepted contact plane (the shared edge of a flat or convex pair of faces) or
   whose normal is within 30 degrees of an accepted one (facets of one curved surface)
------------------------------------------------------------------------- */

void FixTLSPHDie::find_contacts(const Vec3 &p, double R)
{
  cand.clear();
  accepted.clear();
  index.query(p, R, [&](const TLSPH::TriangleIndex::Triangle &t) {
    Contact c;
    c.cp = TLSPH::closest_point_on_triangle(p, t.a, t.b, t.c, c.lam);
    const Vec3 d = p - c.cp;
    c.dist = c.gap = d.norm();
    if (!(c.dist < R)) return;
    c.n = c.dist > 1.0e-12 * R ? Vec3(d / c.dist) : (t.b - t.a).cross(t.c - t.a).normalized();
    c.face = t.id;
    cand.push_back(c);
  });
  std::sort(cand.begin(), cand.end(), [](const Contact &u, const Contact &v) {
    return u.dist < v.dist || (u.dist == v.dist && u.face < v.face);
  });
  // the die's side is a property of the point, told at its closest point on the whole
  // mesh (a further face's closest point on an edge can lie behind that edge from a point
  // outside the die); a centre inside is pushed out the way it came in
  if (oriented && !cand.empty() && inside(cand[0].face, cand[0].lam, p - cand[0].cp)) {
    cand[0].n = -cand[0].n;
    cand[0].gap = -cand[0].dist;
  }
  for (Contact &c : cand) c.nf = surface_load ? surface_normal(c.face, c.lam, c.n) : c.n;
  const double tol = 1.0e-9 * R;
  for (const Contact &c : cand) {
    bool keep = true;
    for (const Contact &a : accepted)
      if (a.n.dot(c.cp - a.cp) <= tol || a.n.dot(c.n) > COS_SAME_FACE) keep = false;
    if (keep) accepted.push_back(c);
  }
}

// the die's normal at the closest point (barycentric coordinates lam) of face f, on
// the side the contact pushes to (n): on a crease (cp on a crease edge, or at a corner on one) n itself, which turns
// continuously around a convex edge and is the same from the faces on either side; else
// the corner normals interpolated with cp's barycentric coordinates (continuous across
// the edges of a smooth surface), on the particle's side of the face
Vec3 FixTLSPHDie::surface_normal(int f, const double *lam, const Vec3 &n) const
{
  int nedge = 0, edge = 0, corner = 0;
  for (int k = 0; k < 3; k++)
    if (lam[k] == 0.0) {
      nedge++;
      edge = k;
    } else
      corner = k;
  const unsigned char cr = crease[f];
  if ((nedge == 1 && (cr & (1 << edge))) || (nedge >= 2 && (cr & (8 << corner)))) return n;
  const auto &cn = corner_normal[f];
  const Vec3 m = (lam[0] * cn[0] + lam[1] * cn[1] + lam[2] * cn[2]).normalized();
  return face_normal[f].dot(n) < 0.0 ? Vec3(-m) : m;
}

// contact force on owned particle i: normal law per face, friction on the resultant
void FixTLSPHDie::contact(int i)
{
  double *pa = peratom[i];
  const double R = rad[i];
  const Vec3 p = Vec3(atom->x[i][0], atom->x[i][1], atom->x[i][2]) - disp;
  accepted.clear();
  if (p.allFinite()) find_contacts(p, surface_load ? REACH_MAX * R : R);
  TLSPH::Mat3 F, Freset;
  const bool spread = pair && !accepted.empty() && pair->deformation(i, F);
  if (spread) Freset = TLSPH::mat_from9(&state->state[i][FixTLSPHState::FTOT]);
  const double m = atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]];
  const Vec3 vi(atom->v[i][0], atom->v[i][1], atom->v[i][2]);
  const bool tally = !update->setupflag;
  vsurf = vi;
  Vec3 Fn = Vec3::Zero();
  double kn_sum = 0.0;
  bool touching = false;
  for (const Contact &c : accepted) {
    double delta = R - c.gap;
    Vec3 vrel = vi - vel;
    double vn = vrel.dot(c.n);    // rate of the overlap, -d delta/dt
    if (spread) {    // the surface point: delta, its velocity, the weights of its force
      // the particle's half thickness across the face, a = R phi(s), s = |F_c^T n_f|
      // (F_c = F F_reset: its initial sphere deformed; phi(s) = s up to s = 1, then
      // rounded to REACH_MAX), and the offset d (since the last reset) to that point,
      // d = F_reset (-a/s N0), N0 = F_c^T n_f / s the face normal in the initial frame:
      // delta = a - dist, a function of the positions whose gradient gives the forces
      // below (on partner j f kappa w_j n_f, on i the rest: the weights blended by kappa)
      const Vec3 FcTn = (F * Freset).transpose() * c.nf;
      const double s = FcTn.norm();
      double dphi;
      const double phi = reach(s, dphi), a = R * phi;
      delta = a - c.gap;
      if (!(delta > 0.0)) continue;
      const Vec3 d = (-a / (s * s)) * (Freset * FcTn);    // n_f . F d = -a
      pair->extrapolation_weights(i, d, wts);
      blend_weights(wts, s * dphi / phi);    // kappa
      limit_weights(wts);
      const Vec3 vs = point_velocity(wts);
      vn += c.nf.dot(vs - vi);
      vrel = vs - vel;
    } else if (!(delta > 0.0))
      continue;    // a candidate of the surface load's longer search
    const double kn = hertz_stiffness(Ec, R, delta);
    const double f = hertz_force(Ec, R, delta, damping, m, vn);
    if (!touching) {    // the nearest contact carries the friction
      vsurf = vrel + vel;
      if (spread) wfirst = wts;
    }
    touching = true;
    Fn += f * c.n;
    if (spread) {
      apply(wts, f * c.nf);
      for (int k = 0; k < 3; k++) fload[3 * i + k] += f * (c.n[k] - c.nf[k]);
    }
    kn_sum += kn;
    estored += hertz_energy(Ec, R, delta);
    if (tally) face_fn[c.face] += f;
    face_pen[c.face] = std::max(face_pen[c.face], delta);
    maxpen = std::max(maxpen, delta);
  }
  if (!touching) {
    for (int k = 0; k < NCOL; k++) pa[k] = 0.0;
    return;
  }
  // the die map counts every face within the contact distance as touched, not only the
  // accepted contact planes: a particle covers about l0 x l0 of a finely meshed surface
  for (const Contact &c : cand)
    if (c.gap < R) face_touched[c.face] = 1.0;
  const Vec3 Ft = friction(pa + HIST, Fn, kn_sum, vsurf - vel, m, i);
  const Vec3 Fc = Fn + Ft;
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
      for (int k = 0; k < NCOL; k++) peratom[i][k] = 0.0;
      continue;
    }
    const double fold[3] = {peratom[i][FX], peratom[i][FX + 1], peratom[i][FX + 2]};
    contact(i);
    if (keep)    // the restart's forces are those the first step pairs with its own
      for (int k = 0; k < 3; k++) peratom[i][FX + k] = fold[k];
    tally_contact_energy(i, fold);
  }
  if (pair) {    // surface loads: the ghosts' shares to their owners, then onto f
    comm->reverse_comm(this);
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < 3; k++) atom->f[i][k] += fload[3 * i + k];
  }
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

// energy the contact takes up over the step: the die's work on particle i minus the
// contact force's work on it, (F_n + F_n+1)/2 . (dD - dx_i), dx_i = dt v(n+1/2) of the
// point the force acts at
void FixTLSPHDie::tally_contact_energy(int i, const double *fold)
{
  if (update->setupflag) return;
  const double *fnew = peratom[i] + FX, dt = update->dt;
  for (int k = 0; k < 3; k++) econtact += 0.5 * (fold[k] + fnew[k]) * (step_disp[k] - dt * vsurf[k]);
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
  for (int k = 0; k < 3; k++) global[k] = -all[k];
  global[9] = all[4];
  global[10] = all[3];
  for (int k = 0; k < 3; k++) global[13 + k] = all[5 + k];
  MPI_Allreduce(&maxpen, &global[12], 1, MPI_DOUBLE, MPI_MAX, world);
  reduced = 1;
}

double FixTLSPHDie::fill_fraction()
{
  std::vector<double> touched(face_touched.size());
  MPI_Allreduce(face_touched.data(), touched.data(), touched.size(), MPI_DOUBLE, MPI_MAX, world);
  double a = 0.0;
  for (size_t f = 0; f < touched.size(); f++) a += touched[f] * face_area[f];
  fill_reduced = 1;
  return a / area_total;
}

double FixTLSPHDie::compute_vector(int n)
{
  if (n >= 3 && n <= 5) return disp[n - 3];
  if (n >= 6 && n <= 8) return vel[n - 6];
  if (n == 11) {
    if (!fill_reduced) global[11] = fill_fraction();
    return global[11];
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
  const int nf = mesh.faces.size();
  std::vector<double> fn(nf), touched(nf), pen(nf);
  MPI_Reduce(face_fn.data(), fn.data(), nf, MPI_DOUBLE, MPI_SUM, 0, world);
  MPI_Reduce(face_touched.data(), touched.data(), nf, MPI_DOUBLE, MPI_MAX, 0, world);
  MPI_Reduce(face_pen.data(), pen.data(), nf, MPI_DOUBLE, MPI_MAX, 0, world);
  const int steps = std::max(face_steps, 1);
  std::fill(face_fn.begin(), face_fn.end(), 0.0);
  face_steps = 0;
  if (comm->me != 0) return;

  const std::string name = fmt::format("{}.{}.vtp", vtp_prefix, update->ntimestep);
  FILE *fp = fopen(name.c_str(), "w");
  if (!fp) error->one(FLERR, "Fix tlsph/die: cannot write VTP file '{}': {}", name, utils::getsyserror());
  const int nv = mesh.vertices.size();
  utils::print(fp,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"{}\" "
             "NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n"
             "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
             "format=\"ascii\">\n",
             nv, nf);
  for (const Vec3 &v : mesh.vertices) {
    const Vec3 x = v + disp;
    utils::print(fp, "{:.10g} {:.10g} {:.10g}\n", x[0], x[1], x[2]);
  }
  utils::print(fp, "</DataArray>\n</Points>\n<CellData Scalars=\"Pressure\">\n"
                 "<DataArray type=\"Float64\" Name=\"Pressure\" format=\"ascii\">\n");
  for (int f = 0; f < nf; f++) utils::print(fp, "{:.10g}\n", fn[f] / (steps * face_area[f]));
  utils::print(fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"Contact\" format=\"ascii\">\n");
  for (int f = 0; f < nf; f++) utils::print(fp, "{}\n", touched[f] > 0.0 ? 1 : 0);
  utils::print(fp, "</DataArray>\n<DataArray type=\"Float64\" Name=\"MaxPenetration\" "
                 "format=\"ascii\">\n");
  for (int f = 0; f < nf; f++) utils::print(fp, "{:.10g}\n", pen[f]);
  utils::print(fp, "</DataArray>\n</CellData>\n<Polys>\n<DataArray type=\"Int32\" "
                 "Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto &t : mesh.faces) utils::print(fp, "{} {} {}\n", t[0], t[1], t[2]);
  utils::print(fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int f = 0; f < nf; f++) utils::print(fp, "{}\n", 3 * (f + 1));
  utils::print(fp, "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  fclose(fp);
}

/* ---------------------------------------------------------------------- */

void FixTLSPHDie::grow_arrays(int nmax)
{
  memory->grow(peratom, nmax, NCOL, "tlsph/die:peratom");
  array_atom = peratom;
}

void FixTLSPHDie::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(peratom[j], peratom[i], NCOL * sizeof(double));
}

void FixTLSPHDie::set_arrays(int i)
{
  for (int k = 0; k < NCOL; k++) peratom[i][k] = 0.0;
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
  const int nf = mesh.faces.size();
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
  const int nf = mesh.faces.size();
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
  m++;
  for (int k = 0; k < NCOL; k++) peratom[nlocal][k] = extra[nlocal][m++];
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
  bytes += (double) mesh.faces.size() * (4 * sizeof(double) + sizeof(mesh.faces[0]));
  bytes += (double) mesh.vertices.size() * sizeof(Vec3);
  bytes += (double) index.triangles().size() * sizeof(TLSPH::TriangleIndex::Triangle) * 2;
  bytes += (double) fload.capacity() * sizeof(double);
  bytes += (double) corner_normal.size() * sizeof(corner_normal[0]) + crease.size();
  bytes += (double) (face_normal.size() + vertex_side.size()) * sizeof(Vec3);
  bytes += (double) edge_side.size() * sizeof(edge_side[0]);
  bytes += (double) (wts.capacity() + wfirst.capacity()) * sizeof(wts[0]);
  return bytes;
}
