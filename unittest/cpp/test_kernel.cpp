// Unit tests for tlsph_kernel.h: normalisation, analytic derivative, support, names.
#include "tlsph_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using TLSPH::Kernel;
using TLSPH::KernelKind;

namespace {

const KernelKind ALL_KINDS[] = {KernelKind::WENDLAND_C2, KernelKind::CUBIC_SPLINE, KernelKind::SPIKY};
constexpr double PI = 3.14159265358979323846;

// integral of W over R^dim by a midpoint rule on r in [0,h] with the 2 pi r / 4 pi r^2 shell measure
double radial_integral(const Kernel &k, double h, int n = 20000)
{
  const double dr = h / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    const double shell = k.dim == 3 ? 4.0 * PI * r * r : 2.0 * PI * r;
    sum += k.w(r, h) * shell * dr;
  }
  return sum;
}

std::string label(const Kernel &k)
{
  return std::string(TLSPH::kernel_name(k.kind)) + " " + std::to_string(k.dim) + "D";
}

}    // namespace

TEST(Kernel, DefaultsAreWendland3D)
{
  Kernel k;
  EXPECT_EQ(k.kind, KernelKind::WENDLAND_C2);
  EXPECT_EQ(k.dim, 3);
}

TEST(Kernel, NormalisedToOne)
{
  for (KernelKind kind : ALL_KINDS)
    for (int dim : {2, 3})
      for (double h : {1.0, 0.37, 2.5}) {
        Kernel k{kind, dim};
        SCOPED_TRACE(label(k) + " h=" + std::to_string(h));
        EXPECT_NEAR(radial_integral(k, h), 1.0, 1e-6);
      }
}

TEST(Kernel, KnownCentreValues)
{
  // W(0) from the documented formulas, h = 2
  const double h = 2.0;
  EXPECT_NEAR((Kernel{KernelKind::WENDLAND_C2, 3}.w(0.0, h)), 21.0 / (2.0 * PI * 8.0), 1e-15);
  EXPECT_NEAR((Kernel{KernelKind::WENDLAND_C2, 2}.w(0.0, h)), 7.0 / (PI * 4.0), 1e-15);
  EXPECT_NEAR((Kernel{KernelKind::CUBIC_SPLINE, 3}.w(0.0, h)), 1.0 / PI, 1e-15);
  EXPECT_NEAR((Kernel{KernelKind::CUBIC_SPLINE, 2}.w(0.0, h)), 10.0 / (7.0 * PI), 1e-15);
  EXPECT_NEAR((Kernel{KernelKind::SPIKY, 3}.w(0.0, h)), 15.0 / (PI * 8.0), 1e-15);
  EXPECT_NEAR((Kernel{KernelKind::SPIKY, 2}.w(0.0, h)), 10.0 / (PI * 4.0), 1e-15);
  // cubic spline at s = 1 (r = h/2): f = 0.25
  EXPECT_NEAR((Kernel{KernelKind::CUBIC_SPLINE, 3}.w(1.0, h)), 0.25 / PI, 1e-15);
}

TEST(Kernel, DerivativeMatchesFiniteDifference)
{
  const double h = 1.3;
  for (KernelKind kind : ALL_KINDS)
    for (int dim : {2, 3}) {
      Kernel k{kind, dim};
      for (double q : {0.05, 0.2, 0.35, 0.5, 0.62, 0.8, 0.97}) {
        SCOPED_TRACE(label(k) + " q=" + std::to_string(q));
        const double r = q * h, eps = 1e-6 * h;
        const double fd = (k.w(r + eps, h) - k.w(r - eps, h)) / (2.0 * eps);
        const double dw = k.dw(r, h);
        EXPECT_LT(dw, 0.0);
        EXPECT_NEAR(dw, fd, 1e-6 * std::fabs(fd));
      }
    }
}

TEST(Kernel, GradientFactorIsDerivativeOverDistance)
{
  // dw_over_r(r) r = dW/dr on both sides of the cubic spline's knot, and 0 outside
  const double h = 1.7;
  for (KernelKind kind : ALL_KINDS)
    for (int dim : {2, 3}) {
      const TLSPH::KernelAt k = Kernel{kind, dim}.at(h);
      for (double q : {0.01, 0.3, 0.49, 0.51, 0.75, 0.99}) {
        SCOPED_TRACE(label(Kernel{kind, dim}) + " q=" + std::to_string(q));
        const double r = q * h;
        EXPECT_NEAR(k.dw_over_r(r) * r, k.dw(r), 1e-13 * std::fabs(k.dw(r)));
      }
      EXPECT_EQ(k.dw_over_r(h), 0.0);
      EXPECT_EQ(k.dw_over_r(2.0 * h), 0.0);
    }
}

TEST(Kernel, ZeroOnAndOutsideSupport)
{
  const double h = 0.8;
  for (KernelKind kind : ALL_KINDS)
    for (int dim : {2, 3}) {
      Kernel k{kind, dim};
      SCOPED_TRACE(label(k));
      EXPECT_EQ(k.w(h, h), 0.0);
      EXPECT_EQ(k.dw(h, h), 0.0);
      EXPECT_EQ(k.w(1.5 * h, h), 0.0);
      EXPECT_EQ(k.dw(1.5 * h, h), 0.0);
      EXPECT_GT(k.w(0.999 * h, h), 0.0);
      EXPECT_LT(k.w(0.999 * h, h), 1e-6 * k.w(0.0, h));    // continuous at the edge
    }
}

TEST(Kernel, NamesRoundTrip)
{
  EXPECT_STREQ(TLSPH::kernel_name(KernelKind::WENDLAND_C2), "wendland");
  EXPECT_STREQ(TLSPH::kernel_name(KernelKind::CUBIC_SPLINE), "cubic");
  EXPECT_STREQ(TLSPH::kernel_name(KernelKind::SPIKY), "spiky");
  for (KernelKind kind : ALL_KINDS) {
    KernelKind out = kind == KernelKind::SPIKY ? KernelKind::WENDLAND_C2 : KernelKind::SPIKY;
    EXPECT_TRUE(TLSPH::parse_kernel(TLSPH::kernel_name(kind), out));
    EXPECT_EQ(out, kind);
  }
  KernelKind out = KernelKind::CUBIC_SPLINE;
  EXPECT_FALSE(TLSPH::parse_kernel("foo", out));
  EXPECT_FALSE(TLSPH::parse_kernel("", out));
  EXPECT_FALSE(TLSPH::parse_kernel("Wendland", out));
  EXPECT_FALSE(TLSPH::parse_kernel(nullptr, out));
  EXPECT_EQ(out, KernelKind::CUBIC_SPLINE);
}
