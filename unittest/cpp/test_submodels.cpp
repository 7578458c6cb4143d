// GoogleTest for the sub-model families of pair tlsph (tlsph_submodel.h, tlsph_eos.h,
// tlsph_strength.h): choosing a model by name, the dispatch to the chosen one, the EOS
// pressure as minus the derivative of its stored energy, and the radial return of every
// plastic model landing on its flow stress.
#include "tlsph_eos.h"
#include "tlsph_failure.h"
#include "tlsph_strength.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace TLSPH;

TEST(SubModel, ChoosesByNameAndDispatchesToTheChosenModel)
{
  EOS eos;
  EXPECT_EQ(EOS::names(), "log, linear, polynomial, none or shock");
  EXPECT_TRUE(eos.is<EOSLog>());    // the first model is the default
  int seen = -1;
  EXPECT_TRUE(eos.choose("polynomial", [&](auto &m) { seen = EOS::index_of<std::decay_t<decltype(m)>>(); }));
  EXPECT_EQ(seen, 2);
  EXPECT_TRUE(eos.is<EOSPolynomial>());
  EXPECT_FALSE(eos.choose("stiffened", [](auto &) {}));
  EXPECT_TRUE(eos.is<EOSPolynomial>());    // an unknown name leaves the choice
  eos.get<EOSPolynomial>().c1 = 3.0;
  const EOSInput at_rest{7.0, 1.0, 1.0, 0.0};
  EXPECT_DOUBLE_EQ(eos.visit([&](const auto &m) { return m.bulk(at_rest); }), 3.0);
  eos.kind = EOS::index_of<EOSLinear>();
  EXPECT_DOUBLE_EQ(eos.visit([&](const auto &m) { return m.bulk(at_rest); }), 7.0);
}

TEST(SubModel, EveryCoefficientHasItsOwnName)
{
  Strength s;
  std::vector<std::string> names;
  s.each_coefficient([&](const char *n, auto &) { names.push_back(n); });
  EXPECT_EQ(names.size(), 10u);    // j2: 2, johnson_cook: 8
  for (size_t i = 0; i < names.size(); i++)
    for (size_t j = i + 1; j < names.size(); j++) EXPECT_NE(names[i], names[j]);
}

// p = -dW/dJ by central differences, W(1) = 0, for every EOS of the family
TEST(EOSModels, PressureIsMinusTheDerivativeOfTheStoredEnergy)
{
  const double K = 175.0;
  EOS eos;
  eos.get<EOSPolynomial>() = {0.1, 175.0, 300.0, 1000.0};
  eos.get<EOSShock>() = {4.57, 1.49, 2.17};    // steel: c0 in mm/us, rho0 7.85 mg/mm^3
  const double rho0 = 7.85;
  auto at = [&](double J) { return EOSInput{K, rho0, J, 0.0}; };
  for (int kind = 0; kind < EOS::count; kind++) {
    eos.kind = kind;
    EXPECT_NEAR(eos.visit([&](const auto &m) { return m.energy(at(1.0)); }), 0.0, 1e-15) << kind;
    for (double J : {0.8, 0.95, 0.99995, 0.999, 1.001, 1.00005, 1.05, 1.3}) {
      const double h = 1e-6;
      const double dW = eos.visit([&](const auto &m) { return m.energy(at(J + h)) - m.energy(at(J - h)); });
      const double p = eos.visit([&](const auto &m) { return m.pressure(at(J)); });
      EXPECT_NEAR(-dW / (2 * h), p, 1e-6 * (std::abs(p) + K)) << "kind " << kind << " J " << J;
    }
  }
}

TEST(EOSModels, PolynomialKeepsItsQuadraticTermToCompression)
{
  const EOSPolynomial p{0.0, 100.0, 50.0, 0.0};
  const double Jc = 1.0 / 1.1, Je = 1.0 / 0.9;    // mu = 0.1 and -0.1
  EXPECT_NEAR(p.pressure({0, 0, Jc, 0}), 100.0 * 0.1 + 50.0 * 0.01, 1e-12);
  EXPECT_NEAR(p.pressure({0, 0, Je, 0}), -100.0 * 0.1, 1e-12);
}

// the shock EOS on its Hugoniot: a shock of particle speed u_p has the speed U_s = c0 + s u_p
// and compresses to eta = u_p / U_s; the Rankine-Hugoniot momentum jump is p = rho0 U_s u_p.
// Heating adds Gamma rho e.
TEST(EOSModels, ShockPressureIsTheHugoniotsAndGrowsWithInternalEnergy)
{
  const EOSShock eos{4.57, 1.49, 2.17};
  const double rho0 = 7.85;
  for (double up : {0.01, 0.1, 0.5, 1.0}) {
    const double Us = 4.57 + 1.49 * up, eta = up / Us;
    EXPECT_NEAR(eos.pressure({0.0, rho0, 1.0 - eta, 0.0}), rho0 * Us * up, 1e-12 * rho0 * Us * up)
        << up;
  }
  const double J = 0.9, e = 0.3;
  EXPECT_NEAR(eos.pressure({0.0, rho0, J, e}) - eos.pressure({0.0, rho0, J, 0.0}), 2.17 * rho0 / J * e,
              1e-12);
}

// the return's plastic strain satisfies the consistency condition svm_trial - 3 G deps =
// sigma_y(eps + deps): exactly for linear hardening, to within the slope's linearisation
// for Johnson-Cook's power law
TEST(StrengthModels, RadialReturnMeetsTheConsistencyCondition)
{
  const double G = 80.0, dt = 1.0;
  Mat3 d = Mat3::Zero();
  d(0, 1) = d(1, 0) = 0.02;    // a shear rate that yields every model in one step
  const double svm_trial = std::sqrt(1.5 * 2.0) * 2.0 * G * 0.02;
  StrengthJ2 j2{};
  j2.sigma_y = 0.5, j2.H = 2.0;
  StrengthJohnsonCook jc{};
  jc.A = 0.4, jc.B = 0.3, jc.n = 0.3, jc.C = 0.0, jc.epsdot0 = 1.0, jc.T0 = 0, jc.Tmelt = 1, jc.m = 1;
  auto residual = [&](const auto &model, double epsp) {
    Mat3 s = Mat3::Zero();
    const double deps = radial_return(model, G, d, dt, s, epsp, 0.0, 0.0);
    EXPECT_GT(deps, 0.0);
    EXPECT_NEAR(std::sqrt(1.5 * s.squaredNorm()), model.yield(epsp + deps, 0.0, 0.0), 1e-12);
    return (svm_trial - 3.0 * G * deps - model.yield(epsp + deps, 0.0, 0.0)) /
           (svm_trial - model.yield(epsp, 0.0, 0.0));
  };
  EXPECT_NEAR(residual(j2, 0.0), 0.0, 1e-13);
  EXPECT_NEAR(residual(j2, 0.3), 0.0, 1e-13);
  EXPECT_NEAR(residual(jc, 0.05), 0.0, 0.01);
  Mat3 s = Mat3::Zero();
  EXPECT_EQ(radial_return(StrengthElastic{}, G, d, dt, s, 0.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(s(0, 1), 2.0 * G * 0.02, 1e-14);    // the trial stress, unreturned
}

// failure kinds: a set, each on by its coefficients; the particle criteria at their limits
TEST(FailureModels, KindsCombineAndFailAtTheirLimits)
{
  Failure f;
  EXPECT_FALSE(f.any());
  f.get<FailureStretch>().s = 0.5;
  EXPECT_TRUE(f.any());
  EXPECT_FALSE(f.particle());    // stretch acts on bonds
  f.get<FailurePrincipalStress>().s = 1.0;
  EXPECT_TRUE(f.particle());
  Mat3 sigma = Mat3::Zero(), F = Mat3::Identity();
  double damage = 0.0;
  sigma(0, 1) = sigma(1, 0) = 0.99;    // pure shear: principal stresses +-0.99
  EXPECT_FALSE(f.particle_fails({0.0, 0.0, 0.0, sigma, F, damage}));
  sigma(0, 1) = sigma(1, 0) = 1.01;
  EXPECT_TRUE(f.particle_fails({0.0, 0.0, 0.0, sigma, F, damage}));

  Failure g;
  g.get<FailurePrincipalStrain>().e = 0.1;
  F(2, 2) = std::sqrt(1.0 + 2.0 * 0.0999);    // Green-Lagrange E_zz = 0.0999
  EXPECT_FALSE(g.particle_fails({0.0, 0.0, 0.0, sigma, F, damage}));
  F(2, 2) = std::sqrt(1.0 + 2.0 * 0.1001);
  EXPECT_TRUE(g.particle_fails({0.0, 0.0, 0.0, sigma, F, damage}));
}

TEST(FailureModels, JohnsonCookDamageSumsStrainOverFailureStrain)
{
  Failure f;
  auto &jc = f.get<FailureJohnsonCook>();
  jc.D1 = 0.05, jc.D2 = 0.1, jc.D3 = -1.5, jc.D4 = 0.0, jc.epsdot0 = 1.0;
  Mat3 sigma = Mat3::Zero(), F = Mat3::Identity();
  sigma(2, 2) = 0.5;    // uniaxial tension: triaxiality 1/3
  const double ef = 0.05 + 0.1 * std::exp(-0.5);
  EXPECT_NEAR(jc.failure_strain(sigma, 0.0), ef, 1e-15);
  double damage = 0.0;
  int steps = 0;
  while (!f.particle_fails({0.0, 0.01 * ef, 0.0, sigma, F, damage})) steps++;
  EXPECT_EQ(steps, 99);    // the 100th increment of ef / 100 reaches D = 1
  EXPECT_NEAR(damage, 1.0, 1e-12);
  sigma(2, 2) = -0.5;    // compression: triaxiality -1/3, a larger failure strain
  EXPECT_NEAR(jc.failure_strain(sigma, 0.0), 0.05 + 0.1 * std::exp(0.5), 1e-15);
}
