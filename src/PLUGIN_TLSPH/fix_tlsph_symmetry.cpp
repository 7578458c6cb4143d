/* ----------------------------------------------------------------------
   TLSPH plugin: fix tlsph/symmetry
   A symmetry plane x_a = p (a = x, y or z) on which the solution is mirror-symmetric. After
   each ghost exchange every atom of the group within the ghost cutoff of the plane, owned
   or ghost, gets an image: a ghost atom at its mirror position (x_a -> 2 p - x_a) with its
   velocity mirrored (v_a -> -v_a) and the rest of its border data as it is. With two or
   three planes the images of images are made too (a quarter or eighth model). Then:
     - neighbour lists see the images, so every kernel sum (phi, the volume fraction,
       contact) is complete at the plane;
     - pair tlsph bonds a particle to the images in its support like to any partner (a
       bond stores the planes it crosses with the partner's tag), so the kernel-corrected
       F, the stress, viscosity and hourglass terms are those of the whole part;
     - before the pair runs, the images take the current positions and velocities of the
       atoms they mirror (pre_force);
     - the forces the step put on an image (the partner's share of a bond, Eq. 12) are the
       mirror of the forces the whole part's mirrored atom puts on its partner, so they
       fold onto the atom the image mirrors, its normal component negated (pre_reverse).
   A term that a style assembles pair by pair and applies to local atoms only (pair tlsph's
   consistency pairs) counts an image pair once on its local side, as the mirror-image pair
   of the whole part does on the other side.
------------------------------------------------------------------------- */

#include "fix_tlsph_symmetry.h"

#include "atom.h"
#include "atom_vec.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "tlsph_args.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

FixTLSPHSymmetry::FixTLSPHSymmetry(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), first_image(0)
{
  TLSPH::KeywordSet given(lmp, "Fix tlsph/symmetry");
  for (int iarg = 3; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    const int axis = key == "x" ? 0 : key == "y" ? 1 : key == "z" ? 2 : -1;
    if (axis < 0)
      error->all(FLERR, "Unknown fix tlsph/symmetry keyword '{}'; expected x, y or z with the "
                        "plane's coordinate", key);
    if (iarg + 2 > narg)
      error->all(FLERR, "Fix tlsph/symmetry {}: expected the plane's coordinate after it", key);
    given.once(key);
    if (axis == 2 && domain->dimension == 2)
      error->all(FLERR, "Fix tlsph/symmetry z: a 2d simulation has no symmetry plane normal to z");
    plane.push_back({axis, TLSPH::arg_number(lmp, "fix tlsph/symmetry", key, arg[iarg + 1]), 0});
  }
  if (plane.empty())
    error->all(FLERR, "Fix tlsph/symmetry needs at least one plane: x, y or z with its coordinate");
  scalar_flag = 1;    // the copies of the model that make the whole part
  global_freq = 1;
  extscalar = 0;
}

int FixTLSPHSymmetry::setmask()
{
  return PRE_NEIGHBOR | PRE_FORCE | PRE_REVERSE;
}

FixTLSPHSymmetry *FixTLSPHSymmetry::find(LAMMPS *lmp)
{
  auto fixes = lmp->modify->get_fix_by_style("^tlsph/symmetry$");
  if (fixes.size() > 1) lmp->error->all(FLERR, "Only one fix tlsph/symmetry may be defined");
  return fixes.empty() ? nullptr : dynamic_cast<FixTLSPHSymmetry *>(fixes[0]);
}

void FixTLSPHSymmetry::init()
{
  find(lmp);
  if (domain->triclinic) error->all(FLERR, "Fix tlsph/symmetry requires an orthogonal box");
  if (force->newton_pair == 0) error->all(FLERR, "Fix tlsph/symmetry requires 'newton on'");
  if (!atom->tag_enable) error->all(FLERR, "Fix tlsph/symmetry requires atom IDs");
  // a bond to an image stores -(8 tag + planes)
  if (atom->map_tag_max > MAXTAGINT / 8)
    error->all(FLERR, "Fix tlsph/symmetry: atom IDs up to {} leave no room for the planes in "
                      "a bond's partner ID (at most {})", atom->map_tag_max, MAXTAGINT / 8);
  for (const Plane &pl : plane)
    if (domain->periodicity[pl.axis])
      error->all(FLERR, "Fix tlsph/symmetry {}: the box is periodic along {}; a symmetry plane "
                        "needs a non-periodic boundary there", "xyz"[pl.axis], "xyz"[pl.axis]);
}

// the side of each plane the group's atoms lie on; none may lie on a plane or across it
void FixTLSPHSymmetry::find_sides()
{
  double **x = atom->x;
  const int *mask = atom->mask;
  for (Plane &pl : plane) {
    const double tiny = 1.0e-9 * (domain->boxhi[pl.axis] - domain->boxlo[pl.axis]);
    bigint n[3] = {0, 0, 0}, all[3];    // below, on, above
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double d = x[i][pl.axis] - pl.pos;
      n[d < -tiny ? 0 : d > tiny ? 2 : 1]++;
    }
    MPI_Allreduce(n, all, 3, MPI_LMP_BIGINT, MPI_SUM, world);
    if (all[1] > 0)
      error->all(FLERR, "Fix tlsph/symmetry {} {}: {} atoms lie on the plane; place the "
                        "particles off it (a lattice offset by half a spacing)",
                 "xyz"[pl.axis], pl.pos, all[1]);
    if (all[0] > 0 && all[2] > 0)
      error->all(FLERR, "Fix tlsph/symmetry {} {}: atoms lie on both sides of the plane ({} "
                        "below, {} above); model one side only",
                 "xyz"[pl.axis], pl.pos, all[0], all[2]);
    pl.side = all[0] > 0 ? -1 : 1;
  }
}

void FixTLSPHSymmetry::setup_pre_neighbor()
{
  find_sides();
  make_images();
}

void FixTLSPHSymmetry::pre_neighbor()
{
  double **x = atom->x;
  for (const Plane &pl : plane)
    for (int i = 0; i < atom->nlocal; i++)
      if ((atom->mask[i] & groupbit) && pl.side * (x[i][pl.axis] - pl.pos) <= 0.0)
        error->one(FLERR, "Fix tlsph/symmetry {} {}: atom {} crossed the symmetry plane",
                   "xyz"[pl.axis], pl.pos, atom->tag[i]);
  make_images();
}

// the images, plane after plane, each pass over every atom so far (images of the
// earlier planes included): those within the ghost cutoff of the plane whose image
// falls within the ghost cutoff of this rank's subdomain
void FixTLSPHSymmetry::make_images()
{
  AtomVec *avec = atom->avec;
  const bool vel = comm->ghost_velocity;
  auto pack = [&](int n, int *list, double *out) {
    return vel ? avec->pack_border_vel(n, list, out, 0, nullptr)
               : avec->pack_border(n, list, out, 0, nullptr);
  };
  int size = 0;    // values per atom of the border data, from packing one atom
  if (atom->nlocal + atom->nghost > 0) {
    int first = 0;
    buf.resize(1024);
    size = pack(1, &first, buf.data());
    // the plugin calls AtomVec through a header of another LAMMPS version where the host
    // ships none: its border data must start as that header's does
    if (size < 6 || size > 1024 || buf[0] != atom->x[0][0] || buf[2] != atom->x[0][2] ||
        (tagint) ubuf(buf[3]).i != atom->tag[0] || (int) ubuf(buf[5]).i != atom->mask[0])
      error->one(FLERR, "Fix tlsph/symmetry: this LAMMPS's atom style packs its border data "
                        "unlike the AtomVec the plugin was built with; rebuild the plugin "
                        "against this LAMMPS's own source tree (-DLAMMPS_SOURCE_DIR)");
  }
  first_image = atom->nlocal + atom->nghost;
  passes.clear();
  planes.clear();
  // the ID map is cleared while it holds what Comm::borders set (its per-atom arrays are
  // sized to that) and set again with the images: atom->map(ID) stays the owned atom or
  // its nearest ghost, and domain->closest_image never picks an image for a partner on
  // the model's side (an image lies farther from every such atom than the atom itself)
  if (atom->map_style != Atom::MAP_NONE) atom->map_clear();
  for (int k = 0; k < (int) plane.size(); k++) {
    const Plane &pl = plane[k];
    const int a = pl.axis, nall = atom->nlocal + atom->nghost;
    const double cut = comm->cutghost[a];
    const double lo = domain->sublo[a] - cut, hi = domain->subhi[a] + cut;
    Pass p;
    p.plane = k;
    p.first = nall;
    p.image_of.assign(nall, -1);
    double **x = atom->x;
    for (int i = 0; i < nall; i++) {
      if (!(atom->mask[i] & groupbit)) continue;
      const double d = pl.side * (x[i][a] - pl.pos), xm = 2.0 * pl.pos - x[i][a];
      if (d > 0.0 && d < cut && xm >= lo && xm <= hi) {
        p.image_of[i] = nall + (int) p.from.size();
        p.from.push_back(i);
      }
    }
    const int n = p.from.size();
    buf.resize((size_t) n * size);
    pack(n, p.from.data(), buf.data());
    if (vel) avec->unpack_border_vel(n, nall, buf.data());
    else avec->unpack_border(n, nall, buf.data());
    atom->nghost += n;
    for (int m = 0; m < n; m++) planes.push_back(planes_of(p.from[m]) | (1 << a));
    passes.push_back(std::move(p));
  }
  if (atom->map_style != Atom::MAP_NONE) atom->map_set();
  refresh_images();
}

int FixTLSPHSymmetry::image(int j, int across) const
{
  for (const Pass &p : passes) {
    if (!(across & (1 << plane[p.plane].axis))) continue;
    if (j < 0 || j >= (int) p.image_of.size()) return -1;
    j = p.image_of[j];
  }
  return j;
}

// images take the positions and velocities of the atoms they mirror
void FixTLSPHSymmetry::refresh_images()
{
  double **x = atom->x, **v = atom->v;
  for (const Pass &p : passes) {
    const int a = plane[p.plane].axis;
    const double twop = 2.0 * plane[p.plane].pos;
    for (int m = 0; m < (int) p.from.size(); m++) {
      const int i = p.from[m], g = p.first + m;
      for (int c = 0; c < 3; c++) {
        x[g][c] = x[i][c];
        v[g][c] = v[i][c];
      }
      x[g][a] = twop - x[i][a];
      v[g][a] = -v[i][a];
    }
  }
}

void FixTLSPHSymmetry::setup_pre_force(int vflag)
{
  pre_force(vflag);
}

void FixTLSPHSymmetry::pre_force(int)
{
  refresh_images();
}

void FixTLSPHSymmetry::setup_pre_reverse(int eflag, int vflag)
{
  pre_reverse(eflag, vflag);
}

// the forces on the images onto the atoms they mirror, the last images first
void FixTLSPHSymmetry::pre_reverse(int, int)
{
  double **f = atom->f;
  for (auto p = passes.rbegin(); p != passes.rend(); ++p) {
    const int a = plane[p->plane].axis;
    for (int m = 0; m < (int) p->from.size(); m++) {
      const int i = p->from[m], g = p->first + m;
      for (int c = 0; c < 3; c++) f[i][c] += c == a ? -f[g][c] : f[g][c];
      f[g][0] = f[g][1] = f[g][2] = 0.0;
    }
  }
}

void FixTLSPHSymmetry::reflect(const Pass &p, int n, bool points)
{
  const int a = plane[p.plane].axis;
  const double twop = 2.0 * plane[p.plane].pos;
  for (int m = 0; m < n; m++) buf[3 * m + a] = points ? twop - buf[3 * m + a] : -buf[3 * m + a];
}

// 2, 4 or 8: a die's reaction and an energy of the model times this are the whole part's
double FixTLSPHSymmetry::compute_scalar()
{
  return 1 << plane.size();
}

double FixTLSPHSymmetry::memory_usage()
{
  double bytes = (double) planes.capacity() * sizeof(int) + buf.capacity() * sizeof(double);
  for (const Pass &p : passes)
    bytes += (double) (p.from.capacity() + p.image_of.capacity()) * sizeof(int);
  return bytes;
}
