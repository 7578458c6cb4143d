/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: triangle surfaces for rigid dies, with no LAMMPS dependency.
   - STL reader (ASCII or binary, detected from the content); every problem is thrown
     as std::runtime_error whose message names the file and the position in it.
   - Point-triangle closest point (Ericson, Real-Time Collision Detection, 5.1.5).
   - TriangleIndex: a bounding-volume hierarchy over triangles for sphere queries.
------------------------------------------------------------------------- */
#ifndef TLSPH_STL_H
#define TLSPH_STL_H

#include "tlsph_tensor.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace TLSPH {

// an indexed triangle mesh; vertices with bitwise equal coordinates are merged
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  int ndegenerate = 0;    // facets skipped because they have (next to) no area
  bool binary = false;    // which STL flavour the file was
};

// parse STL content; name is used in messages only
Mesh parse_stl(const char *data, std::size_t size, const std::string &name);
// read and parse an STL file
Mesh read_stl(const std::string &path);

// closest point to p on triangle (a, b, c); lam (if given) gets its barycentric
// coordinates, exactly zero for the corners it is not on when it is on an edge or corner
Vec3 closest_point_on_triangle(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c,
                               double *lam = nullptr);

// Bounding-volume hierarchy over a set of triangles: query() visits every triangle whose
// bounding box comes within r of a point. Leaves hold at most LEAF triangles.
class TriangleIndex {
 public:
  struct Triangle {
    Vec3 a, b, c;
    int id;    // the caller's triangle number
  };
  void build(std::vector<Triangle> tris);
  const std::vector<Triangle> &triangles() const { return tri; }

  template <class Visit> void query(const Vec3 &p, double r, Visit &&visit) const
  {
    if (node.empty()) return;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    const double r2 = r * r;
    while (top > 0) {
      const Node &n = node[stack[--top]];
      if (box_distance2(n, p) > r2) continue;
      if (n.count > 0) {
        for (int k = n.first; k < n.first + n.count; k++) visit(tri[k]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

 private:
  static constexpr int LEAF = 4;
  struct Node {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    int first = 0;    // leaf: first triangle; inner node: index of the left child (right = +1)
    int count = 0;    // leaf: number of triangles; inner node: 0
  };
  std::vector<Triangle> tri;
  std::vector<Node> node;
  void split(int inode, int begin, int end, int depth);
  static double box_distance2(const Node &n, const Vec3 &p)
  {
    const Vec3 d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
    return d.squaredNorm();
  }
};

}    // namespace TLSPH
#endif
