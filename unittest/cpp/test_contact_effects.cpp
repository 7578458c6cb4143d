// Unit tests for tlsph_contact.h and tlsph_effects.h: the contact law's stored energy is the
// integral of its force (through the stiffening at delta_s = R/5), its stiffness is the
// force's slope, and the artificial viscosity's damping rate is the slope of its force
// with respect to the approach speed along the bond, and so is the viscous hourglass form's.
#include "tlsph_contact.h"
#include "tlsph_effects.h"

#include <gtest/gtest.h>

#include <cmath>

using TLSPH::Vec3;

namespace {

constexpr double EC = 80.0, R = 0.5;

// Simpson's rule of f over [0, d]
template <class F> double simpson(F f, double d, int n = 4000)
{
  const double h = d / n;
  double s = f(0.0) + f(d);
  for (int k = 1; k < n; k++) s += (k % 2 ? 4.0 : 2.0) * f(k * h);
  return s * h / 3.0;
}

}    // namespace

TEST(Contact, StoredEnergyIsTheIntegralOfTheForce)
{
  auto f = [](double d) { return TLSPH::hertz_elastic(EC, R, d); };
  for (double d : {0.01, 0.05, 0.1, 0.1 + 1e-9, 0.15, 0.2, 0.3}) {
    // split at delta_s so that each piece is smooth
    const double ds = TLSPH::CONTACT_STIFFEN * R;
    const double integral = d <= ds ? simpson(f, d)
        : simpson(f, ds) + simpson([&](double u) { return f(ds + u); }, d - ds);
    EXPECT_NEAR(TLSPH::hertz_energy(EC, R, d), integral, 1e-9 * integral) << d;
  }
  EXPECT_EQ(TLSPH::hertz_energy(EC, R, 0.0), 0.0);
}

TEST(Contact, StiffnessIsTheSlopeOfTheForce)
{
  for (double d : {0.02, 0.08, 0.12, 0.2, 0.3}) {
    const double e = 1e-7;
    const double slope =
        (TLSPH::hertz_elastic(EC, R, d + e) - TLSPH::hertz_elastic(EC, R, d - e)) / (2 * e);
    EXPECT_NEAR(TLSPH::hertz_stiffness(EC, R, d), slope, 1e-6 * slope) << d;
  }
}

TEST(Viscosity, DampingRateIsTheSlopeOfTheForceAlongTheBond)
{
  const Vec3 dx(0.9, 0.2, -0.1);
  const double r2 = dx.squaredNorm(), dw = -0.7, h = 2.01, vol = 1.1, mj = 7.7e-6, c = 5994.0;
  for (double q2 : {0.0, 0.5}) {
    for (double w : {-3.0, -0.2}) {    // approach speed along the bond (dv . e)
      const Vec3 dv = w * dx / std::sqrt(r2) + Vec3(0.0, 0.3, 0.4).cross(dx);
      double rate = 0.0;
      const Vec3 f = TLSPH::viscosity_force(dx, dv, r2, dw, h, vol, mj, c, 0.6, q2, &rate);
      EXPECT_EQ(f, TLSPH::viscosity_force(dx, dv, r2, dw, h, vol, mj, c, 0.6, q2));
      // the rate times r^2 is the slope of the force along e = dx/r with respect to the
      // relative speed w = dv . e (positive: a faster approach pushes i harder away from j)
      const double e = 1e-6, rn = std::sqrt(r2);
      const Vec3 dvp = dv + e * dx / rn, dvm = dv - e * dx / rn;
      const double fp = TLSPH::viscosity_force(dx, dvp, r2, dw, h, vol, mj, c, 0.6, q2).dot(dx) / rn;
      const double fm = TLSPH::viscosity_force(dx, dvm, r2, dw, h, vol, mj, c, 0.6, q2).dot(dx) / rn;
      const double slope = (fp - fm) / (2 * e);
      EXPECT_NEAR(rate * r2, slope, 1e-6 * std::fabs(slope)) << q2 << " " << w;
    }
  }
  // separating bonds: no force, the q1 rate remains (a bound for the step)
  double rate = 0.0;
  const Vec3 f = TLSPH::viscosity_force(dx, dx, r2, dw, h, vol, mj, c, 0.6, 0.5, &rate);
  EXPECT_EQ(f, Vec3::Zero());
  EXPECT_GT(rate, 0.0);
}

TEST(Hourglass, ViscousDampingRateIsTheSlopeOfTheForceAlongTheBond)
{
  const Vec3 dx(0.9, 0.2, -0.1), dX(1.0, 0.1, 0.0);
  TLSPH::Mat3 Fd;
  Fd << 0.1, -0.3, 0.0, 0.2, 0.05, 0.1, 0.0, 0.4, -0.2;
  const double r2 = dx.squaredNorm(), rn = std::sqrt(r2), coeff = 3.7;
  const Vec3 dv(0.5, -1.0, 0.3);
  double rate = 0.0;
  const Vec3 f = TLSPH::hourglass_viscous_force(Fd, dX, dx, dv, r2, coeff, &rate);
  EXPECT_EQ(f, TLSPH::hourglass_viscous_force(Fd, dX, dx, dv, r2, coeff));
  const double e = 1e-6;
  const double fp = TLSPH::hourglass_viscous_force(Fd, dX, dx, dv + e * dx / rn, r2, coeff).dot(dx) / rn;
  const double fm = TLSPH::hourglass_viscous_force(Fd, dX, dx, dv - e * dx / rn, r2, coeff).dot(dx) / rn;
  const double slope = (fp - fm) / (2 * e);
  EXPECT_NEAR(rate * r2, slope, 1e-6 * std::fabs(slope));
  EXPECT_GT(rate, 0.0);
}

// The viscosity switch: 0 for isochoric flow and rigid rotation, |tr D| / (|tr D| + |dev D|)
// for a uniaxial compression (0.5505), the same in any rotated frame (D is objective), and
// 1 - O(1e-4) for a pure expansion or compression
TEST(Viscosity, SwitchSeparatesVolumetricFromIsochoricFlow)
{
  using TLSPH::Mat3;
  const double c = 6000.0, h = 2.0, eps = 1.0e-4 * c / h;
  const double rate = 1.0e3 * eps;    // rates well above the floor
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = rate;    // simple shear: isochoric, rotating
  EXPECT_EQ(TLSPH::viscosity_switch(shear, c, h), 0.0);
  Mat3 spin = Mat3::Zero();
  spin(0, 1) = rate;
  spin(1, 0) = -rate;
  EXPECT_EQ(TLSPH::viscosity_switch(spin, c, h), 0.0);
  const Mat3 upset = Eigen::Vector3d(0.5 * rate, 0.5 * rate, -rate).asDiagonal();    // isochoric
  EXPECT_NEAR(TLSPH::viscosity_switch(upset, c, h), 0.0, 1e-15);
  const Mat3 front = Eigen::Vector3d(-rate, 0.0, 0.0).asDiagonal();    // uniaxial strain
  const double expect = rate / (rate + rate * std::sqrt(2.0 / 3.0) + eps);
  EXPECT_NEAR(TLSPH::viscosity_switch(front, c, h), expect, 1e-14);
  const Mat3 Q = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
  EXPECT_NEAR(TLSPH::viscosity_switch(Q * front * Q.transpose(), c, h), expect, 1e-12);
  const Mat3 bulk = -rate * Mat3::Identity();
  EXPECT_NEAR(TLSPH::viscosity_switch(bulk, c, h), 1.0, 1.0e-3);
}
