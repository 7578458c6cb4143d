// GoogleTest for TLSPH::FlowTable: exact interpolation of functions the scheme reproduces
// (linear in strain, in ln(rate) and in temperature), the slope, the clamping at the axes'
// ends, the packed form, and the table checks with the line they name.
#include "tlsph_flow_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

using TLSPH::FlowTable;

namespace {

// sigma = (1 + 0.5 eps)(1 + 0.1 ln rate)(2 - T / 1000): trilinear in (eps, ln rate, T)
double exact(double e, double r, double T)
{
  return (1.0 + 0.5 * e) * (1.0 + 0.1 * std::log(r)) * (2.0 - T / 1000.0);
}

std::string grid_csv(bool shuffled)
{
  std::ostringstream os;
  os.precision(17);
  os << "# a test table\nTemperature, strain, strain_rate, flow_stress\n";
  const double strains[] = {0.0, 0.2, 1.0}, rates[] = {0.01, 1.0, 100.0}, temps[] = {300.0, 900.0};
  for (int k = 0; k < 18; k++) {
    const int m = shuffled ? (7 * k + 3) % 18 : k;
    const double e = strains[m % 3], r = rates[(m / 3) % 3], T = temps[m / 9];
    os << T << ", " << e << "," << r << " ," << exact(e, r, T) << "\n";
  }
  return os.str();
}

void expect_error(const std::string &csv, const std::string &words)
{
  try {
    FlowTable::parse_csv(csv, "t.csv");
    FAIL() << "no error for:\n" << csv;
  } catch (std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}    // namespace

TEST(FlowTable, InterpolatesTrilinearlyInStrainLogRateAndTemperature)
{
  const FlowTable t = FlowTable::parse_csv(grid_csv(true), "t.csv");
  EXPECT_EQ(t.size(FlowTable::STRAIN), 3);
  EXPECT_EQ(t.size(FlowTable::RATE), 3);
  EXPECT_EQ(t.size(FlowTable::TEMPERATURE), 2);
  for (double e : {0.0, 0.1, 0.2, 0.55, 1.0})
    for (double r : {0.01, 0.3, 1.0, 20.0, 100.0})
      for (double T : {300.0, 450.0, 900.0}) {
        EXPECT_NEAR(t.stress(e, r, T), exact(e, r, T), 1e-12) << e << " " << r << " " << T;
        if (e > 0.0 && e < 1.0 && e != 0.2)
          EXPECT_NEAR(t.slope(e, r, T), 0.5 * (1.0 + 0.1 * std::log(r)) * (2.0 - T / 1000.0),
                      1e-12);
      }
}

TEST(FlowTable, HoldsTheEndValuesOutsideItsRange)
{
  const FlowTable t = FlowTable::parse_csv(grid_csv(false), "t.csv");
  EXPECT_NEAR(t.stress(3.0, 1.0, 300.0), exact(1.0, 1.0, 300.0), 1e-12);      // past the last strain
  EXPECT_EQ(t.slope(3.0, 1.0, 300.0), 0.0);
  EXPECT_NEAR(t.stress(0.5, 1e-6, 300.0), t.stress(0.5, 0.01, 300.0), 1e-12);  // below the rates
  EXPECT_NEAR(t.stress(0.5, 0.0, 300.0), t.stress(0.5, 0.01, 300.0), 1e-12);   // a rate of zero
  EXPECT_NEAR(t.stress(0.5, 1.0, 2000.0), t.stress(0.5, 1.0, 900.0), 1e-12);   // hotter
}

TEST(FlowTable, OneColumnPerAxisIsOptional)
{
  const FlowTable t = FlowTable::parse_csv("strain,flow_stress\n0,0.3\n1,0.5\n", "t.csv");
  EXPECT_NEAR(t.stress(0.25, 123.0, 999.0), 0.35, 1e-15);
  EXPECT_NEAR(t.slope(0.25, 1.0, 0.0), 0.2, 1e-15);
  const FlowTable flat = FlowTable::parse_csv("strain,flow_stress\n0,0.3\n", "t.csv");
  EXPECT_EQ(flat.stress(2.0, 1.0, 0.0), 0.3);    // one point: perfectly plastic
  EXPECT_EQ(flat.slope(2.0, 1.0, 0.0), 0.0);
}

TEST(FlowTable, PackedFormGivesTheSameTable)
{
  const FlowTable t = FlowTable::parse_csv(grid_csv(false), "t.csv");
  const std::vector<double> flat = t.pack();
  const FlowTable u = FlowTable::unpack(flat.data(), flat.size());
  for (double e : {0.05, 0.7})
    for (double r : {0.05, 7.0}) EXPECT_EQ(u.stress(e, r, 500.0), t.stress(e, r, 500.0));
  EXPECT_THROW(FlowTable::unpack(flat.data(), flat.size() - 1), std::runtime_error);
}

TEST(FlowTable, ChecksTheTableAndNamesTheLine)
{
  expect_error("", "no header line");
  expect_error("strain,flow_stress\n", "no data rows");
  expect_error("strain,stress\n0,1\n", "line 1: unknown column 'stress'");
  expect_error("strain,strain_rate\n0,1\n", "must name the columns strain and flow_stress");
  expect_error("strain,flow_stress,strain\n", "given twice");
  expect_error("strain,flow_stress\n0,0.3\n0.5,abc\n", "line 3: flow_stress: expected a number, got 'abc'");
  expect_error("strain,flow_stress\n0,0.3\n0.5\n", "line 3: 1 values, the header has 2");
  expect_error("strain,flow_stress\n0,0.3\n0.5,-0.1\n", "line 3: flow_stress must be > 0");
  expect_error("strain,flow_stress\n-1,0.3\n", "line 2: strain must be >= 0");
  expect_error("strain,strain_rate,flow_stress\n0,0,0.3\n", "strain_rate must be > 0");
  expect_error("strain,flow_stress\n0,0.3\n0,0.4\n", "line 3: the grid point of this row was given before");
  expect_error("strain,strain_rate,flow_stress\n0,1,0.3\n1,1,0.4\n0,10,0.5\n",
               "no row for strain 1, strain_rate 10");
  expect_error("strain,flow_stress\n0,nan\n", "expected a number, got 'nan'");
  EXPECT_THROW(FlowTable::read_csv("/nonexistent/table.csv"), std::runtime_error);
}
