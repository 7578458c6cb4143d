// Unit tests for tlsph_tensor.h: Voigt packing, polar decomposition, strains, von Mises, grain ellipsoid.
#include "tlsph_tensor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using TLSPH::Mat3;
using TLSPH::Vec3;

namespace {

// rotation from a random unit quaternion (uniform on SO(3))
Mat3 random_rotation(std::mt19937 &rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// 180 degree rotation about a random axis (quaternion with w = 0)
Mat3 random_half_turn(std::mt19937 &rng)
{
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(0.0, n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// SPD matrix with random principal axes and stretches log-uniform in [lo, hi]
Mat3 random_spd(std::mt19937 &rng, double lo, double hi)
{
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  const Vec3 l(std::exp(u(rng)), std::exp(u(rng)), std::exp(u(rng)));
  const Mat3 Q = random_rotation(rng);
  return Q * l.asDiagonal() * Q.transpose();
}

// max-abs entry of a matrix difference
double maxdiff(const Mat3 &a, const Mat3 &b)
{
  return (a - b).cwiseAbs().maxCoeff();
}

// the rotations the polar tests run on: random, random half turns and half turns about fixed axes
std::vector<Mat3> test_rotations(std::mt19937 &rng)
{
  std::vector<Mat3> rs;
  for (int i = 0; i < 100; ++i) rs.push_back(random_rotation(rng));
  for (int i = 0; i < 30; ++i) rs.push_back(random_half_turn(rng));
  for (const Vec3 &axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(1, -1, 0)})
    rs.push_back(Eigen::AngleAxisd(EIGEN_PI, axis.normalized()).toRotationMatrix());
  rs.push_back(Mat3::Identity());
  return rs;
}

// checks polar_decomposition(R0 U0) against R0, U0
void check_polar(const Mat3 &R0, const Mat3 &U0)
{
  Mat3 R, U;
  ASSERT_TRUE(TLSPH::polar_decomposition(R0 * U0, R, U));
  EXPECT_LT(maxdiff(R, R0), 1e-10);
  EXPECT_LT(maxdiff(U, U0), 1e-10);
  EXPECT_LT(maxdiff(R.transpose() * R, Mat3::Identity()), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_EQ(U, U.transpose());
}

}    // namespace

TEST(Tensor, Sym6RoundTrip)
{
  const double v[6] = {1.5, -2.0, 3.25, 4.0, -5.5, 6.0};
  const Mat3 m = TLSPH::sym_from6(v);
  EXPECT_EQ(m(0, 0), 1.5);
  EXPECT_EQ(m(1, 1), -2.0);
  EXPECT_EQ(m(2, 2), 3.25);
  EXPECT_EQ(m(0, 1), 4.0);
  EXPECT_EQ(m(1, 0), 4.0);
  EXPECT_EQ(m(0, 2), -5.5);
  EXPECT_EQ(m(2, 0), -5.5);
  EXPECT_EQ(m(1, 2), 6.0);
  EXPECT_EQ(m(2, 1), 6.0);
  double w[6];
  TLSPH::sym_to6(m, w);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(w[i], v[i]) << "component " << i;
  EXPECT_EQ(TLSPH::sym_from6(w), m);
}

TEST(Tensor, PolarRandomRotationsAndStretches)
{
  std::mt19937 rng(12345);
  for (const Mat3 &R0 : test_rotations(rng))
    for (int j = 0; j < 3; ++j) {
      SCOPED_TRACE(j);
      check_polar(R0, random_spd(rng, 0.1, 10.0));
    }
}

TEST(Tensor, PolarExtremeStretches)
{
  std::mt19937 rng(777);
  const Mat3 axes = random_rotation(rng);
  const Vec3 stretch[] = {Vec3(10, 1, 1), Vec3(0.1, 1, 1), Vec3(10, 1, 0.1), Vec3(10, 10, 0.1), Vec3(0.1, 0.1, 10)};
  for (const Mat3 &R0 : test_rotations(rng))
    for (const Vec3 &l : stretch) {
      check_polar(R0, l.asDiagonal().toDenseMatrix());
      check_polar(R0, axes * l.asDiagonal() * axes.transpose());
    }
}

TEST(Tensor, PolarNearRotation)
{
  // the typical case: F a rotation times a small strain
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (int i = 0; i < 200; ++i) {
    Mat3 e;
    e << u(rng), u(rng), u(rng), 0, u(rng), u(rng), 0, 0, u(rng);
    check_polar(random_rotation(rng), Mat3::Identity() + e + e.transpose());
  }
  check_polar(Mat3::Identity(), Mat3::Identity());
}

TEST(Tensor, PolarRejectsBadInput)
{
  Mat3 R, U;
  const Mat3 reflect = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  Mat3 F = reflect * Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_FALSE(TLSPH::polar_decomposition(F, R, U));
  EXPECT_EQ(R, Mat3::Identity());
  EXPECT_EQ(U, F);

  EXPECT_FALSE(TLSPH::polar_decomposition(Mat3::Zero(), R, U));
  Mat3 singular = Mat3::Identity();
  singular(2, 2) = 0.0;
  EXPECT_FALSE(TLSPH::polar_decomposition(singular, R, U));

  F = Mat3::Identity();
  F(1, 2) = std::numeric_limits<double>::quiet_NaN();
  R.setZero();
  EXPECT_FALSE(TLSPH::polar_decomposition(F, R, U));
  EXPECT_EQ(R, Mat3::Identity());
  F(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(TLSPH::polar_decomposition(F, R, U));
}

TEST(Tensor, GreenLagrangeAndLogStrainUniaxial)
{
  const Mat3 F = Vec3(2.0, 1.0, 1.0).asDiagonal();
  Mat3 expect = Mat3::Zero();
  expect(0, 0) = 1.5;
  EXPECT_LT(maxdiff(TLSPH::green_lagrange(F), expect), 1e-15);
  expect(0, 0) = std::log(2.0);
  EXPECT_LT(maxdiff(TLSPH::log_strain(F), expect), 1e-14);
  EXPECT_LT(TLSPH::green_lagrange(Mat3::Identity()).norm(), 1e-16);
  // E depends on the right stretch only: E(Q U) = (U^2 - I)/2
  std::mt19937 rng(8);
  const Mat3 U = random_spd(rng, 0.5, 2.0);
  EXPECT_LT(maxdiff(TLSPH::green_lagrange(random_rotation(rng) * U), 0.5 * (U * U - Mat3::Identity())), 1e-14);
}

TEST(Tensor, LogStrainOfRotationIsZero)
{
  std::mt19937 rng(99);
  for (const Mat3 &Q : test_rotations(rng)) EXPECT_LT(TLSPH::log_strain(Q).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Tensor, LogStrainMatchesSpectralLogAndIsObjective)
{
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(std::log(0.3), std::log(3.0));
  for (int i = 0; i < 200; ++i) {
    const Vec3 l(std::exp(u(rng)), std::exp(u(rng)), std::exp(u(rng)));
    const Mat3 A = random_rotation(rng);
    const Mat3 F = random_rotation(rng) * A * l.asDiagonal() * A.transpose();
    const Mat3 H = TLSPH::log_strain(F);
    const Mat3 expect = A * Vec3(l.array().log()).asDiagonal() * A.transpose();
    EXPECT_LT(maxdiff(H, expect), 1e-12);
    EXPECT_LT(maxdiff(TLSPH::log_strain(random_rotation(rng) * F), H), 1e-12);
    EXPECT_NEAR(H.trace(), std::log(F.determinant()), 1e-12);    // volumetric part is ln J
  }
}

TEST(Tensor, LogStrainNearlyRepeatedStretches)
{
  // uniaxial-like states, where a closed-form eigensolver alone loses about half the digits
  std::mt19937 rng(555);
  for (double amp : {0.5, 1e-2, 1e-4})
    for (double split : {0.0, 1e-12, 1e-9, 1e-6})
      for (int i = 0; i < 50; ++i) {
        const Vec3 l(1.0 + amp, 1.0 - 0.5 * amp, (1.0 - 0.5 * amp) * (1.0 + split * amp));
        const Mat3 A = random_rotation(rng);
        const Mat3 F = random_rotation(rng) * A * l.asDiagonal() * A.transpose();
        const Mat3 expect = A * Vec3(l.array().log()).asDiagonal() * A.transpose();
        EXPECT_LT(maxdiff(TLSPH::log_strain(F), expect), 1e-13) << "amp " << amp << " split " << split;
      }
}

TEST(Tensor, DeviatorAndVonMises)
{
  for (double s : {3.5, -250.0, 1e6}) {
    const Mat3 uni = Vec3(0.0, s, 0.0).asDiagonal();
    EXPECT_NEAR(TLSPH::von_mises(uni), std::fabs(s), 1e-12 * std::fabs(s));
    const Mat3 hydro = s * Mat3::Identity();
    EXPECT_LT(TLSPH::von_mises(hydro), 1e-12 * std::fabs(s));
    EXPECT_LT(TLSPH::deviator(hydro).norm(), 1e-12 * std::fabs(s));
    // uniaxial plus any pressure: same von Mises stress
    EXPECT_NEAR(TLSPH::von_mises(uni + hydro), std::fabs(s), 1e-12 * std::fabs(s));
  }
  Mat3 shear = Mat3::Zero();
  shear(0, 2) = shear(2, 0) = 2.0;
  EXPECT_NEAR(TLSPH::von_mises(shear), 2.0 * std::sqrt(3.0), 1e-14);
  const double v[6] = {1, 2, 6, 0.5, -1, 3};
  const Mat3 d = TLSPH::deviator(TLSPH::sym_from6(v));
  EXPECT_NEAR(d.trace(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(d(0, 0), -2.0);
  EXPECT_DOUBLE_EQ(d(0, 1), 0.5);
}

TEST(Tensor, StretchEllipsoid)
{
  std::mt19937 rng(31337);
  std::vector<Mat3> rots = test_rotations(rng);
  for (size_t i = 0; i < rots.size(); ++i) {
    const Mat3 &Q = rots[i];
    // F = Q diag(3,2,1) and, with the same left stretch, F = Q diag(3,2,1) Q^T P for another rotation P
    const Mat3 D = Vec3(3.0, 2.0, 1.0).asDiagonal();
    for (const Mat3 &F : {Mat3(Q * D), Mat3(Q * D * Q.transpose() * rots[(i + 7) % rots.size()])}) {
      Vec3 st;
      Eigen::Quaterniond q;
      ASSERT_TRUE(TLSPH::stretch_ellipsoid(F, st, q));
      EXPECT_LT((st - Vec3(1.0, 2.0, 3.0)).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_GE(q.w(), 0.0);
      EXPECT_NEAR(q.norm(), 1.0, 1e-14);
      const Mat3 E = q.toRotationMatrix();
      EXPECT_NEAR(std::fabs(E.col(0).dot(Q.col(2))), 1.0, 1e-10);    // x axis -> smallest stretch
      EXPECT_NEAR(std::fabs(E.col(1).dot(Q.col(1))), 1.0, 1e-10);
      EXPECT_NEAR(std::fabs(E.col(2).dot(Q.col(0))), 1.0, 1e-10);    // z axis -> largest stretch
    }
  }
  Vec3 st;
  Eigen::Quaterniond q;
  EXPECT_FALSE(TLSPH::stretch_ellipsoid(Vec3(-1.0, 2.0, 3.0).asDiagonal(), st, q));
}

TEST(Tensor, StretchEllipsoidDiagonalisesLeftStretch)
{
  // any V P (V SPD, P a rotation), including (nearly) repeated stretches: the quaternion's rotation E must
  // satisfy E^T V E = diag(stretches), stretches ascending
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> u(0.2, 5.0);
  for (int i = 0; i < 600; ++i) {
    Vec3 l(u(rng), u(rng), u(rng));
    if (i % 3 == 1) l(1) = l(0) * (1.0 + 1e-15 * (i % 7));
    if (i % 3 == 2) l(1) = l(2) = l(0) * (1.0 + 1e-14 * (i % 5));
    const Mat3 A = random_rotation(rng);
    const Mat3 V = A * l.asDiagonal() * A.transpose();
    Vec3 st;
    Eigen::Quaterniond q;
    ASSERT_TRUE(TLSPH::stretch_ellipsoid(V * random_rotation(rng), st, q));
    EXPECT_LE(st(0), st(1));
    EXPECT_LE(st(1), st(2));
    std::sort(l.data(), l.data() + 3);
    EXPECT_LT((st - l).cwiseAbs().maxCoeff(), 1e-12);
    const Mat3 E = q.toRotationMatrix();
    EXPECT_LT(maxdiff(E.transpose() * V * E, Mat3(st.asDiagonal())), 1e-12);
    EXPECT_GE(q.w(), 0.0);
  }
}

TEST(Tensor, LimitAspectKeepsAxesAndTheThicknessAcrossTheNormal)
{
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Mat3 A = random_rotation(rng);
    const Vec3 half(0.3 + 0.1 * (i % 5), 1.0, 2.5 + 0.5 * (i % 3));    // ratio 5 to 14
    const Mat3 S = A * Vec3(half.array().square()).asDiagonal() * A.transpose();
    const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Mat3 L = TLSPH::limit_aspect(S, 2.0, n);
    // half-axes of L (ascending): the square roots of its eigenvalues
    const Vec3 st = Eigen::SelfAdjointEigenSolver<Mat3>(L).eigenvalues().cwiseSqrt();
    EXPECT_NEAR(st(2) / st(0), 2.0, 1e-10);
    EXPECT_NEAR(n.dot(L * n), n.dot(S * n), 1e-12 * n.dot(S * n));
    // the axes are S's: L commutes with S
    EXPECT_LT(maxdiff(L * S, S * L), 1e-10 * S.norm() * L.norm());
    // the middle axis keeps its place in log space: ln(mid) - mean scaled like the extremes
    const Vec3 ln = half.array().log(), lnL = st.array().log();
    const double t = std::log(2.0) / (ln(2) - ln(0));
    EXPECT_NEAR((lnL(1) - lnL.mean()), t * (ln(1) - ln.mean()), 1e-10);
  }
  // within the limit: unchanged
  const Mat3 S = Vec3(1.0, 1.5, 3.9).asDiagonal();
  EXPECT_EQ(TLSPH::limit_aspect(S, 2.0, Vec3(0.0, 0.0, 1.0)), S);
}
