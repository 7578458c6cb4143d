/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the surface of a rigid die, with no LAMMPS dependency.
   The placed triangle mesh, what the contact needs of it (the smoothed normals and
   creases of the surface load, the side normals of an oriented die), the bounding-volume
   hierarchy of the triangles near this rank's particles, and the contact search of a
   particle centre against it (fix tlsph/die does the forces).
------------------------------------------------------------------------- */
#ifndef TLSPH_DIE_SURFACE_H
#define TLSPH_DIE_SURFACE_H

#include "tlsph_stl.h"

#include <array>
#include <vector>

namespace TLSPH {

class DieSurface {
 public:
  struct Contact {      // one particle-face contact
    Vec3 cp, n;         // closest point on the face, unit vector of the push (out of the die)
    double dist, gap;   // distance to the face; gap = -dist where the centre is inside
    int face;
    double lam[3];      // cp's barycentric coordinates on the face
    Vec3 nf;            // surface_normal(): smoothed normal at cp, on a crease n
    double weight;      // share of the face's force (find_contacts: 0 < weight <= 1)
  };

  // take the mesh and place it: scaled about the origin, rotated by angle (degrees) about
  // axis, then shifted
  void place(Mesh m, double scale, const Vec3 &axis, double angle, const Vec3 &shift);
  // what the contact asks of the mesh: smooth, the corner normals and creases of the
  // surface load; sides, the side normals of an oriented die. Returns the number of
  // shared edges whose two facets are wound against each other (sides need none).
  int analyse(bool smooth, bool sides);

  const Mesh &mesh() const { return mesh_; }
  double face_area(int f) const { return area_[f]; }
  double area() const { return area_total_; }
  Vec3 lower() const;    // the placed mesh's bounding box
  Vec3 upper() const;

  // make the index hold every face near the box [lo, hi]: nothing to do while the box
  // indexed last contains it, else index the faces that overlap [lo, hi] widened by margin
  void cover(const Vec3 &lo, const Vec3 &hi, const Vec3 &margin);
  std::size_t indexed() const { return index_.triangles().size(); }

  // contacts of a centre at p (die frame) within the search distance R: every face
  // closer than R, nearest first, each weighted by how little it duplicates the other
  // faces' contacts (see the .cpp), those of weight zero left out; cand gets all faces
  // within R
  void find_contacts(const Vec3 &p, double R, std::vector<Contact> &cand,
                     std::vector<Contact> &accepted) const;
  // d nf / d p of a contact that find_contacts returned (surface load only): how its
  // smoothed normal turns as the centre moves and the closest point slides over the
  // face or along an edge; zero on a crease (where nf is the closest-point direction)
  Mat3 normal_gradient(const Contact &c) const;

  double memory_usage() const;

 private:
  Mesh mesh_;
  std::vector<double> area_;
  double area_total_ = 0.0;
  bool smooth_ = false, sides_ = false;
  std::vector<Vec3> face_normal_;    // unit, right-hand winding
  // per face, its normal at each corner: the area-weighted mean of the normals of the
  // faces at that vertex within 45 degrees of its own (a smooth die surface)
  std::vector<std::array<Vec3, 3>> corner_normal_;
  // per face, bit k: the edge opposite corner k is a crease (its faces more than 45
  // degrees apart, or a boundary edge); bit 3 + k: corner k lies on a crease
  std::vector<unsigned char> crease_;
  std::vector<std::array<Vec3, 3>> edge_side_;    // side normals, per face edge
  std::vector<Vec3> vertex_side_;                 // and per vertex
  TriangleIndex index_;                            // this rank's triangles
  Vec3 index_lo_ = Vec3::Constant(1.0e300), index_hi_ = Vec3::Constant(-1.0e300);
  mutable std::vector<double> share_, shadow_;    // find_contacts' scratch
  mutable std::vector<int> shadow_first_;
  mutable std::vector<std::pair<int, double>> shadow_on_;

  void smooth_normals(const std::vector<std::vector<int>> &,
                      const std::vector<std::array<int, 3>> &);
  void side_normals(const std::vector<std::vector<int>> &, const std::vector<std::array<int, 3>> &);
  bool inside(int, const double *, const Vec3 &) const;
  bool on_crease(int, int, int, int) const;
  Vec3 surface_normal(int, const double *, const Vec3 &) const;
};

}    // namespace TLSPH
#endif
