// GoogleTest for TLSPH::DieSurface: the side of a point (inside or outside an oriented
// die) against the exact answer for a closed cube and an open plane, the push direction
// of a crossed centre, the count of facets wound against their neighbours, the
// turning of the surface load's normal against central differences, and a contact
// selection that changes continuously as a particle moves over a faceted concave corner.
#include "tlsph_die_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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

// a concave corner along y (|y| <= 3): the wall x = 0 (z 1 .. 3) and the floor z = 0
// (x 1 .. 3) joined by a fillet of radius 1 about (1, 0, 1) in segments facets
Mesh fillet_corner(int segments)
{
  Mesh m;
  std::vector<std::pair<double, double>> xz = {{0.0, 3.0}};
  for (int i = 0; i <= segments; i++) {
    const double a = M_PI * (1.0 + 0.5 * i / segments);
    xz.emplace_back(1.0 + std::cos(a), 1.0 + std::sin(a));
  }
  xz.emplace_back(3.0, 0.0);
  for (const auto &[x, z] : xz) {
    m.vertices.emplace_back(x, -3.0, z);
    m.vertices.emplace_back(x, 3.0, z);
  }
  for (int i = 0; i + 1 < (int) xz.size(); i++) {
    const int p = 2 * i, t = 2 * i + 1, q = 2 * i + 2, r = 2 * i + 3;
    m.faces.push_back({p, r, t});
    m.faces.push_back({p, q, r});
  }
  return m;
}

// a shallow concave bowl: a fan of segments facets about the apex (0, 0, 0), each rising
// at slope degrees to the rim at radius 1
Mesh bowl(int segments, double slope)
{
  Mesh m;
  m.vertices.emplace_back(0.0, 0.0, 0.0);
  for (int i = 0; i < segments; i++) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(std::cos(a), std::sin(a), std::tan(slope * M_PI / 180.0));
  }
  for (int i = 0; i < segments; i++) m.faces.push_back({0, 1 + i, 1 + (i + 1) % segments});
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
  // over the top face's diagonal: its two facets share the one contact
  s.find_contacts(Vec3(0.5, 0.5, 0.9), 0.3, cand, acc);
  ASSERT_EQ(acc.size(), 2u);
  for (const auto &c : acc) {
    EXPECT_NEAR(c.weight, 0.5, 1e-12);
    EXPECT_GT(c.gap, 0.0);
    EXPECT_NEAR(c.n[2], -1.0, 1e-12);    // towards the centre: the wrong way out
  }
  s.find_contacts(Vec3(0.3, 0.6, 0.9), 0.3, cand, acc);    // over one facet
  ASSERT_EQ(acc.size(), 1u);
  EXPECT_EQ(acc[0].weight, 1.0);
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

/* the push sum_c w_c (R - gap_c)^(3/2) n_c of the selected contacts along straight paths
   through a faceted concave corner (facets 30, 15, 7.5 and 3.75 degrees apart, where the
   selection's cone and plane tests act and facets tie in distance at the bisectors) is
   continuous. Each step is halved while one half carries most of the step's change: a
   continuous change spreads over both halves and stops that within a level or two, a
   jump stays in one half, and one still above 1e-8 over 1e-14 is a jump. A selection by
   hard tests (one face per 30 degree cone, none behind an accepted plane) gives 22749,
   33, 317 and 371 jumps on these paths. Steps within 0.03 of the surface are not checked:
   the two-sided die's push turns over there as the path passes through it. */
TEST(DieSurface, ContactSelectionIsContinuous)
{
  std::vector<DieSurface::Contact> cand, acc;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto &[segments, R] :
       {std::pair{3, 0.5}, std::pair{6, 0.5}, std::pair{12, 0.8}, std::pair{24, 0.5}}) {
    const DieSurface s = placed(fillet_corner(segments), false);
    auto push = [&](const Vec3 &p) {
      s.find_contacts(p, R, cand, acc);
      Vec3 g = Vec3::Zero();
      for (const auto &c : acc) g += c.weight * std::pow(std::max(R - c.gap, 0.0), 1.5) * c.n;
      return g;
    };
    int jumps = 0, partial = 0;
    std::function<void(const Vec3 &, const Vec3 &, const Vec3 &, const Vec3 &)> check =
        [&](const Vec3 &p, const Vec3 &q, const Vec3 &gp, const Vec3 &gq) {
          const double change = (gq - gp).norm();
          if (change < 1e-8) return;
          for (const Vec3 &x : {p, q}) {
            s.find_contacts(x, R, cand, acc);
            if (!acc.empty() && acc[0].dist < 0.03) return;
          }
          if ((q - p).norm() < 1e-14) {
            if (jumps++ < 5)
              ADD_FAILURE() << segments << " facets: jump " << change << " at " << p.transpose();
            return;
          }
          const Vec3 m = 0.5 * (p + q), gm = push(m);
          if ((gm - gp).norm() > 0.6 * change) check(p, m, gp, gm);
          if ((gq - gm).norm() > 0.6 * change) check(m, q, gm, gq);
        };
    const double h = 1e-4;
    for (int path = 0; path < 30; path++) {
      // from 0.05 .. 0.3 off the fillet, 0.6 long in a random direction (mostly in xz)
      const double a = M_PI * (1.0 + 0.5 * u(rng)), r = 1.0 - 0.05 - 0.25 * u(rng);
      const Vec3 p0(1.0 + r * std::cos(a), 0.3 * u(rng), 1.0 + r * std::sin(a));
      const double b = 2.0 * M_PI * u(rng);
      const Vec3 dir = Vec3(std::cos(b), 0.2 * (u(rng) - 0.5), std::sin(b)).normalized();
      Vec3 p = p0, gp = push(p);
      for (int k = 0; k < (int) (0.6 / h); k++) {
        const Vec3 q = p + h * dir, gq = push(q);
        for (const auto &c : acc) partial += c.weight < 1.0;
        check(p, q, gp, gq);
        p = q;
        gp = gq;
      }
    }
    EXPECT_EQ(jumps, 0) << segments << " facets";
    EXPECT_GT(partial, 1000) << segments << " facets";    // the paths do cross the faded tests
  }
}

// above the apex of a concave bowl its six facets tie in distance: they carry one contact
// between them, a sixth each, pushing straight up; off the axis the shares move smoothly
// to the nearer facets and still make one contact (within 3 %, while the plane test fades)
TEST(DieSurface, TiedFacetsShareOneContact)
{
  const DieSurface s = placed(bowl(6, 8.0), false);
  std::vector<DieSurface::Contact> cand, acc;
  s.find_contacts(Vec3(0.0, 0.0, 0.2), 0.3, cand, acc);
  ASSERT_EQ(acc.size(), 6u);
  Vec3 push = Vec3::Zero();
  for (const auto &c : acc) {
    EXPECT_NEAR(c.weight, 1.0 / 6.0, 1e-12);
    push += c.weight * c.n;
  }
  EXPECT_NEAR(push[2], acc[0].n[2], 1e-12);
  EXPECT_NEAR(std::hypot(push[0], push[1]), 0.0, 1e-12);
  for (double x = 0.001; x < 0.035; x += 0.001) {    // beyond, facets 20-40 degrees off join
    s.find_contacts(Vec3(x, 0.3 * x, 0.2), 0.3, cand, acc);
    double sum = 0.0;
    for (const auto &c : acc) sum += c.weight;
    EXPECT_NEAR(sum, 1.0, 0.03) << x;
  }
}
