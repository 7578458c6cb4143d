/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: fix tlsph/symmetry
   Symmetry planes normal to the box axes: the particles near a plane see their mirror
   images across it as ghost atoms, so that kernel sums, bonds, contact and every
   neighbour-list term are complete there, as in the whole part.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_TLSPH_SYMMETRY_H
#define LMP_FIX_TLSPH_SYMMETRY_H

#include "comm.h"
#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixTLSPHSymmetry : public Fix {
 public:
  // what a style's per-atom communication carries: scalars (copied to an image as they
  // are), positions (reflected in the plane) or vectors (their normal component negated)
  enum Payload { SCALARS, POINTS, VECTORS };

  FixTLSPHSymmetry(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_neighbor() override;
  void pre_neighbor() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void setup_pre_reverse(int, int) override;
  void pre_reverse(int, int) override;
  double compute_scalar() override;
  double memory_usage() override;

  static FixTLSPHSymmetry *find(class LAMMPS *);
  // the planes an atom is the image across (bit 1 << axis for each), 0 for an atom itself
  int planes_of(int j) const { return j < first_image ? 0 : planes[j - first_image]; }
  // the image of atom j across the given planes, -1 if it was not made (too far)
  int image(int j, int across) const;

  // the values a style's forward communication gave the ghosts, onto the images
  template <class T> void forward(T *obj, Payload what)
  {
    for (const Pass &p : passes) {
      const int n = p.from.size();
      if (n == 0) continue;
      buf.resize((size_t) n * obj->comm_forward);
      obj->pack_forward_comm(n, const_cast<int *>(p.from.data()), buf.data(), 0, nullptr);
      if (what == POINTS) reflect(p, n, true);
      obj->unpack_forward_comm(n, p.first, buf.data());
    }
  }
  // what a style summed on the images (forces, loads), onto the atoms they mirror,
  // the last images first (an image of an image folds onto an image)
  template <class T> void fold(T *obj, Payload what)
  {
    for (auto p = passes.rbegin(); p != passes.rend(); ++p) {
      const int n = p->from.size();
      if (n == 0) continue;
      buf.resize((size_t) n * obj->comm_reverse);
      obj->pack_reverse_comm(n, p->first, buf.data());
      if (what == VECTORS) reflect(*p, n, false);
      obj->unpack_reverse_comm(n, const_cast<int *>(p->from.data()), buf.data());
    }
  }

 private:
  struct Plane {
    int axis;
    double pos;
    int side;    // +1: the material lies above pos, -1 below (from the atoms, at setup)
  };
  // the images one plane made: atoms first, first + 1, ... mirror from[0], from[1], ...
  struct Pass {
    int plane, first;
    std::vector<int> from;
    std::vector<int> image_of;    // per atom before the pass: its image's index or -1
  };
  std::vector<Plane> plane;
  std::vector<Pass> passes;
  std::vector<int> planes;    // per image: the planes it mirrors across
  int first_image;            // index of the first image (nlocal + nghost of Comm)
  std::vector<double> buf;

  void find_sides();
  void make_images();
  void refresh_images();
  void reflect(const Pass &p, int n, bool points);
};

}    // namespace LAMMPS_NS

// comm->forward_comm(obj), the images included
template <class T>
void tlsph_forward_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::FixTLSPHSymmetry *mirror, T *obj,
                        LAMMPS_NS::FixTLSPHSymmetry::Payload what = LAMMPS_NS::FixTLSPHSymmetry::SCALARS)
{
  comm->forward_comm(obj);
  if (mirror) mirror->forward(obj, what);
}

// comm->reverse_comm(obj), the images' shares folded onto the atoms they mirror first
template <class T>
void tlsph_reverse_comm(LAMMPS_NS::Comm *comm, LAMMPS_NS::FixTLSPHSymmetry *mirror, T *obj,
                        LAMMPS_NS::FixTLSPHSymmetry::Payload what)
{
  if (mirror) mirror->fold(obj, what);
  comm->reverse_comm(obj);
}

#endif
