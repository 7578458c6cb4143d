// GoogleTest for tlsph_stl: closest point on a triangle, the triangle BVH against brute
// force, and one mesh read identically from ASCII and binary STL.
#include "tlsph_stl.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <set>
#include <string>

using TLSPH::Vec3;

namespace {

// closest point by dense sampling of the triangle (reference)
Vec3 sampled_closest(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c)
{
  Vec3 best = a;
  const int n = 400;
  for (int i = 0; i <= n; i++)
    for (int j = 0; i + j <= n; j++) {
      const Vec3 q = a + (double(i) / n) * (b - a) + (double(j) / n) * (c - a);
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
  return best;
}

}    // namespace

TEST(StlGeometry, ClosestPointMatchesSampling)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int t = 0; t < 40; t++) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    const Vec3 cp = TLSPH::closest_point_on_triangle(p, a, b, c);
    const Vec3 ref = sampled_closest(p, a, b, c);
    const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    EXPECT_LE((cp - p).norm(), (ref - p).norm() + 1e-12);
    EXPECT_NEAR((cp - p).norm(), (ref - p).norm(), 2.0 * edge / 400);
  }
  // exact cases: face interior, edge, vertex
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(TLSPH::closest_point_on_triangle(Vec3(0.2, 0.3, 5), a, b, c).isApprox(Vec3(0.2, 0.3, 0)));
  EXPECT_TRUE(TLSPH::closest_point_on_triangle(Vec3(0.5, -3, 1), a, b, c).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(TLSPH::closest_point_on_triangle(Vec3(2, 2, 0), a, b, c).isApprox(Vec3(0.5, 0.5, 0)));
  EXPECT_TRUE(TLSPH::closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c).isApprox(a));
}

// the barycentric coordinates given with the closest point: they rebuild it, they are
// exactly zero for the corners a point on an edge or at a corner is not on, and none is
// zero inside the face (what the die's crease and inside tests read)
TEST(StlGeometry, ClosestPointBarycentrics)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int t = 0; t < 200; t++) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    double lam[3];
    const Vec3 cp = TLSPH::closest_point_on_triangle(p, a, b, c, lam);
    EXPECT_NEAR(lam[0] + lam[1] + lam[2], 1.0, 1e-12);
    EXPECT_LE((lam[0] * a + lam[1] * b + lam[2] * c - cp).norm(), 1e-12);
    for (double l : lam) EXPECT_GE(l, 0.0);
  }
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  double lam[3];
  TLSPH::closest_point_on_triangle(Vec3(0.2, 0.3, 5), a, b, c, lam);
  EXPECT_TRUE(lam[0] > 0.0 && lam[1] > 0.0 && lam[2] > 0.0);
  TLSPH::closest_point_on_triangle(Vec3(0.5, -3, 1), a, b, c, lam);    // edge ab
  EXPECT_EQ(lam[2], 0.0);
  EXPECT_DOUBLE_EQ(lam[1], 0.5);
  TLSPH::closest_point_on_triangle(Vec3(2, 2, 0), a, b, c, lam);    // edge bc
  EXPECT_EQ(lam[0], 0.0);
  TLSPH::closest_point_on_triangle(Vec3(-1, 0.5, 0), a, b, c, lam);    // edge ac
  EXPECT_EQ(lam[1], 0.0);
  TLSPH::closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c, lam);    // corner a
  EXPECT_TRUE(lam[0] == 1.0 && lam[1] == 0.0 && lam[2] == 0.0);
}

TEST(StlGeometry, BvhQueryFindsExactlyTheNearbyTriangles)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 10.0), s(-0.5, 0.5);
  std::vector<TLSPH::TriangleIndex::Triangle> tris;
  for (int k = 0; k < 3000; k++) {
    const Vec3 o(u(rng), u(rng), u(rng));
    tris.push_back({o, o + Vec3(s(rng), s(rng), s(rng)), o + Vec3(s(rng), s(rng), s(rng)), k});
  }
  TLSPH::TriangleIndex index;
  index.build(tris);
  ASSERT_EQ(index.triangles().size(), tris.size());
  for (int q = 0; q < 200; q++) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double r = 0.6;
    std::set<int> found, expect;
    index.query(p, r, [&](const TLSPH::TriangleIndex::Triangle &t) {
      if ((TLSPH::closest_point_on_triangle(p, t.a, t.b, t.c) - p).norm() < r) found.insert(t.id);
    });
    for (const auto &t : tris)
      if ((TLSPH::closest_point_on_triangle(p, t.a, t.b, t.c) - p).norm() < r) expect.insert(t.id);
    EXPECT_EQ(found, expect);
  }
}

TEST(StlGeometry, AsciiAndBinaryGiveTheSameMesh)
{
  const float v[2][9] = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0.5f}};
  std::string ascii = "solid t\n", binary(80, ' ');
  const uint32_t n = 2;
  binary.append(reinterpret_cast<const char *>(&n), 4);
  for (const auto &f : v) {
    ascii += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; k++)
      ascii += "vertex " + std::to_string(f[3 * k]) + " " + std::to_string(f[3 * k + 1]) + " " +
          std::to_string(f[3 * k + 2]) + "\n";
    ascii += "endloop\nendfacet\n";
    const float rec[12] = {0, 0, 0, f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8]};
    binary.append(reinterpret_cast<const char *>(rec), sizeof(rec));
    binary.append(2, '\0');
  }
  ascii += "endsolid t\n";
  const TLSPH::Mesh a = TLSPH::parse_stl(ascii.data(), ascii.size(), "a");
  const TLSPH::Mesh b = TLSPH::parse_stl(binary.data(), binary.size(), "b");
  EXPECT_FALSE(a.binary);
  EXPECT_TRUE(b.binary);
  ASSERT_EQ(a.vertices.size(), 4u);    // the shared edge's two vertices are merged
  ASSERT_EQ(a.faces, b.faces);
  for (size_t k = 0; k < a.vertices.size(); k++) EXPECT_EQ(a.vertices[k], b.vertices[k]);
}
