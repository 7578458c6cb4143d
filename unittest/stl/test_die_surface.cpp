// GoogleTest for TLSPH::DieSurface: the side of a point (inside or outside an oriented
// die) against the exact answer for a closed cube and an open plane, the push direction
// of a crossed centre, the count of facets wound against their neighbours, and the
// turning of the surface load's normal against central differences.
#include "tlsph_die_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using TLSPH::DieSurface;
using TLSPH::Mesh;
using TLSPH::Vec3;

namespace {

// unit cube [0, 1]^3, every facet counter-clockwise seen from outside (normals out)
Mesh cube()
{
  Mesh m;
  for (int k = 0; k < 8; k++) m.vertices.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto &q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// square [-2, 2]^2 at z = 0 in 2 x 2 cells, normals +z: an open die
Mesh plane()
{
  Mesh m;
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) m.vertices.emplace_back(-2.0 + 2.0 * i, -2.0 + 2.0 * j, 0.0);
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) {
      const int a = 3 * j + i;
      m.faces.push_back({a, a + 1, a + 4});
      m.faces.push_back({a, a + 4, a + 3});
    }
  return m;
}

// upper half of a cylinder of radius 2 along y (|y| <= 3) in segments facets, normals out
Mesh half_cylinder(int segments)
{
  Mesh m;
  for (int i = 0; i <= segments; i++) {
    const double a = M_PI * i / segments;
    m.vertices.emplace_back(2.0 * std::cos(a), -3.0, 2.0 * std::sin(a));
    m.vertices.emplace_back(2.0 * std::cos(a), 3.0, 2.0 * std::sin(a));
  }
  for (int i = 0; i < segments; i++) {
    const int p = 2 * i, t = 2 * i + 1, q = 2 * i + 2, r = 2 * i + 3;
    m.faces.push_back({p, t, r});
    m.faces.push_back({p, r, q});
  }
  return m;
}

DieSurface placed(Mesh m, bool sides, bool smooth = false)
{
  DieSurface s;
  s.place(std::move(m), 1.0, Vec3(0, 0, 1), 0.0, Vec3::Zero());
  EXPECT_EQ(s.analyse(smooth, sides), 0);
  s.cover(Vec3::Constant(-5.0), Vec3::Constant(5.0), Vec3::Zero());
  return s;
}

}    // namespace

// points within 0.3 of the cube's surface, near faces, edges and corners: the nearest
// contact says inside exactly when the point is in the cube, and pushes it out
TEST(DieSurface, OrientedCubeTellsInsideFromOutside)
{
  const DieSurface s = placed(cube(), true);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  std::vector<DieSurface::Contact> cand, acc;
  int ninside = 0, ntested = 0;
  for (int t = 0; t < 4000; t++) {
    const Vec3 p(u(rng), u(rng), u(rng));
    s.find_contacts(p, 0.3, cand, acc);
    if (acc.empty()) continue;
    const bool in = (p.array() > 0.0).all() && (p.array() < 1.0).all();
    const DieSurface::Contact &c = acc[0];
    ASSERT_EQ(c.gap < 0.0, in) << p.transpose();
    EXPECT_NEAR(std::abs(c.gap), c.dist, 0.0);
    // the push: out of the cube, from p towards the surface when inside
    const Vec3 moved = p + (c.dist + 1e-9) * c.n;
    if (in) EXPECT_LE((moved - c.cp).norm(), 1e-6);
    for (size_t k = 1; k < acc.size(); k++) EXPECT_GT(acc[k].gap, 0.0);    // only the nearest flips
    ninside += in;
    ntested++;
  }
  EXPECT_GT(ninside, 200);
  EXPECT_GT(ntested - ninside, 200);
}

// without sides every face is two-sided: nothing is ever inside
TEST(DieSurface, UnorientedDieIsTwoSided)
{
  const DieSurface s = placed(cube(), false);
  std::vector<DieSurface::Contact> cand, acc;
  s.find_contacts(Vec3(0.5, 0.5, 0.9), 0.3, cand, acc);
  ASSERT_EQ(acc.size(), 1u);
  EXPECT_GT(acc[0].gap, 0.0);
  EXPECT_NEAR(acc[0].n[2], -1.0, 1e-12);    // towards the centre: the wrong way out
}

// an open die has an inside behind its faces, not beyond its boundary; the inner edges
// and the inner vertex (0, 0, 0) use the side normals of edges and vertices
TEST(DieSurface, OpenPlaneHasNoInsideBeyondItsBoundary)
{
  const DieSurface s = placed(plane(), true);
  std::vector<DieSurface::Contact> cand, acc;
  for (const Vec3 &p : {Vec3(0.7, 0.3, -0.1), Vec3(0.0, 0.4, -0.1), Vec3(0.0, 0.0, -0.2)}) {
    s.find_contacts(p, 0.5, cand, acc);
    ASSERT_FALSE(acc.empty());
    EXPECT_LT(acc[0].gap, 0.0) << p.transpose();
    EXPECT_NEAR(acc[0].n[2], 1.0, 1e-12);
  }
  s.find_contacts(Vec3(2.1, 0.0, -0.1), 0.5, cand, acc);    // past the boundary edge x = 2
  ASSERT_FALSE(acc.empty());
  EXPECT_GT(acc[0].gap, 0.0);
}

// one facet of the cube wound the other way: its three edges join facets wound against it
TEST(DieSurface, CountsFacetsWoundAgainstTheirNeighbours)
{
  Mesh m = cube();
  std::swap(m.faces[0][1], m.faces[0][2]);
  DieSurface s;
  s.place(std::move(m), 1.0, Vec3(0, 0, 1), 0.0, Vec3::Zero());
  EXPECT_EQ(s.analyse(false, true), 3);
}

// d nf / dp against central differences of nf at points near a smooth faceted cylinder
// (interpolated corner normals, in the faces and on their shared edges; points whose
// nearest face or feature changes within the difference step are skipped), and zero on
// the creases of a cube (edges and corners, where nf is the closest-point direction)
TEST(DieSurface, NormalGradientMatchesCentralDifferences)
{
  const DieSurface cyl = placed(half_cylinder(12), false, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-1.6, 1.6), uy(-2.5, 2.5), uz(0.2, 2.4);
  std::vector<DieSurface::Contact> cand, acc;
  const double h = 1e-6;
  auto features = [](const DieSurface::Contact &c) {
    return (c.lam[0] == 0.0) + (c.lam[1] == 0.0) + (c.lam[2] == 0.0);
  };
  int tested[2] = {0, 0};    // in a face, on an edge
  for (int t = 0; t < 20000; t++) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    cyl.find_contacts(p, 0.3, cand, acc);
    if (acc.empty() || features(acc[0]) > 1) continue;
    const DieSurface::Contact c = acc[0];
    const TLSPH::Mat3 J = cyl.normal_gradient(c);
    bool same = true;
    TLSPH::Mat3 fd;
    for (int k = 0; k < 3 && same; k++) {
      Vec3 nf[2];
      for (int side = 0; side < 2; side++) {
        cyl.find_contacts(p + (side ? -h : h) * Vec3::Unit(k), 0.3, cand, acc);
        same = same && !acc.empty() && acc[0].face == c.face && features(acc[0]) == features(c);
        if (same) nf[side] = acc[0].nf;
      }
      if (same) fd.col(k) = (nf[0] - nf[1]) / (2.0 * h);
    }
    if (!same) continue;
    ASSERT_LT((J - fd).norm(), 1e-6 * (1.0 + fd.norm())) << p.transpose() << "\n" << J << "\n" << fd;
    EXPECT_GT(fd.norm(), 0.01);    // the normal does turn
    tested[features(c)]++;
  }
  EXPECT_GT(tested[0], 1000);
  EXPECT_GT(tested[1], 20);

  const DieSurface box = placed(cube(), true, true);
  std::uniform_real_distribution<double> u(-0.25, 1.25);
  int creases = 0;
  for (int t = 0; t < 4000; t++) {
    const Vec3 p(u(rng), u(rng), u(rng));
    box.find_contacts(p, 0.3, cand, acc);
    if (acc.empty() || features(acc[0]) == 0) continue;
    EXPECT_EQ(box.normal_gradient(acc[0]).norm(), 0.0) << p.transpose();
    creases++;
  }
  EXPECT_GT(creases, 200);
}
