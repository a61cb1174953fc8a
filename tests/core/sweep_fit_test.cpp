// fit_sweep against sweeps of known truth: sector means whose error is a
// known polynomial (the fit must give it back), and a sweep collected from
// frames of a tool with a known magnetic bias at a known azimuth.
#include "core/sweep_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.hpp"
#include "core/sweep_collector.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

// A known error delta(phi) = alpha - alpha'(phi) of order 3.
TrigPolynomial known_error() {
  TrigPolynomial p;
  p.order = 3;
  p.coefficients = {2.0, 4.0, -3.0, 0.8, 0.5, -0.2, 0.1};  // a0, a1, b1, a2, b2, a3, b3
  return p;
}

// Sector means at a station of true azimuth az: the raw azimuth is az - delta(phi).
Sweep sweep_with_error(const TrigPolynomial& delta, double az, int sectors, double inclination = 45.0) {
  Sweep s;
  s.sectors = sectors;
  s.inclination_deg = inclination;
  for (int i = 0; i < sectors; ++i) {
    SectorMean& m = s.sector[static_cast<std::size_t>(i)];
    m.toolface_deg = 360.0 * i / sectors + 1.5;  // not exactly on the sector centres
    m.azimuth_raw_deg = wrap_360(az - delta.evaluate_deg(m.toolface_deg));
    m.inclination_deg = inclination;
    m.count = 5;
  }
  return s;
}

SweepReference given(double az) {
  SweepReference r;
  r.azimuth_deg = az;
  r.mode = ReferenceMode::fixed;
  r.given = true;
  return r;
}

TEST(SweepFit, GivesBackAKnownErrorPolynomial) {
  const TrigPolynomial truth = known_error();
  const Sweep sweep = sweep_with_error(truth, 30.0, 12);
  const SweepFit f = fit_sweep(sweep, given(30.0), 3, {});
  ASSERT_TRUE(f.fit.ok()) << to_string(f.fit.status);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_NEAR(f.fit.polynomial.coefficients[i], truth.coefficients[i], 1e-9) << i;
  EXPECT_LT(f.fit.residual_rms, 1e-9);
  EXPECT_LT(f.fit.residual_max_abs, 1e-9);
  // Corrected, every sector reads the station's true azimuth.
  EXPECT_NEAR(angle_diff(f.station_azimuth_deg, 30.0), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.station_inclination_deg, 45.0);
  EXPECT_EQ(f.reference.mode, ReferenceMode::fixed);
  EXPECT_TRUE(f.reference.given);
}

TEST(SweepFit, BeforeFiguresAreThoseOfTheUncorrectedSectors) {
  const TrigPolynomial truth = known_error();
  const Sweep sweep = sweep_with_error(truth, 350.0, 12);  // across north: angles wrap
  double max_abs = 0.0, sum_sq = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double d = truth.evaluate_deg(sweep.sector[static_cast<std::size_t>(i)].toolface_deg);
    max_abs = std::max(max_abs, std::abs(d));
    sum_sq += d * d;
  }
  const SweepFit f = fit_sweep(sweep, given(350.0), 3, {});
  EXPECT_NEAR(f.before_max_abs_deg, max_abs, 1e-9);
  EXPECT_NEAR(f.before_rms_deg, std::sqrt(sum_sq / 12.0), 1e-9);
  EXPECT_GT(f.before_max_abs_deg, 5.0);
  EXPECT_NEAR(angle_diff(f.station_azimuth_deg, 350.0), 0.0, 1e-9);
}

// Every sector weighs the same, however many samples it holds.
TEST(SweepFit, SectorCountsDoNotWeighTheFit) {
  const TrigPolynomial truth = known_error();
  Sweep a = sweep_with_error(truth, 120.0, 12);
  Sweep b = a;
  b.sector[3].count = 500;
  b.sector[7].count = 1;
  const SweepFit fa = fit_sweep(a, given(120.0), 3, {});
  const SweepFit fb = fit_sweep(b, given(120.0), 3, {});
  for (std::size_t i = 0; i < 7; ++i)
    EXPECT_DOUBLE_EQ(fa.fit.polynomial.coefficients[i], fb.fit.polynomial.coefficients[i]);
}

// A wrong reference shifts a0 by twice the error (a0/2 is the constant) and
// nothing else: the polynomial cannot see the constant part by itself.
TEST(SweepFit, AReferenceOffsetGoesIntoTheConstantTerm) {
  const TrigPolynomial truth = known_error();
  const Sweep sweep = sweep_with_error(truth, 80.0, 12);
  const SweepFit f = fit_sweep(sweep, given(82.5), 3, {});
  ASSERT_TRUE(f.fit.ok());
  EXPECT_NEAR(f.fit.polynomial.a0(), truth.a0() + 5.0, 1e-9);
  for (std::size_t i = 1; i < 7; ++i) EXPECT_NEAR(f.fit.polynomial.coefficients[i], truth.coefficients[i], 1e-9);
  EXPECT_NEAR(angle_diff(f.station_azimuth_deg, 82.5), 0.0, 1e-9);
}

TEST(SweepFit, TooFewSectorsForTheOrderIsRefusedAndLeavesNoStationAzimuth) {
  const Sweep sweep = sweep_with_error(known_error(), 30.0, 5);  // order 3 needs 7
  const SweepFit f = fit_sweep(sweep, given(30.0), 3, {});
  EXPECT_FALSE(f.fit.ok());
  EXPECT_EQ(f.fit.status, TrigFitStatus::too_few_angles);
  EXPECT_DOUBLE_EQ(f.station_azimuth_deg, 0.0);
  EXPECT_GT(f.before_max_abs_deg, 0.0) << "the before figures are there even when the fit is refused";
}

// From frames: a tool at I 90, A 30 with a tool-fixed bias of a few percent
// of the field, rotated; the collector's sweep fitted against the true
// azimuth leaves noise-level residuals and puts the station back at 30.
TEST(SweepFit, ASweepCollectedFromABiasedToolAtAKnownAzimuth) {
  test::SyntheticStation st;
  st.inclination_deg = 90.0;
  st.azimuth_deg = 30.0;
  st.field = {50000.0, 60.0};
  st.interference.bias = Eigen::Vector3d(600.0, -900.0, 400.0);
  test::SyntheticTool tool(2);
  SweepConfig config;
  SweepCollector collector(config);
  bool complete = false;
  for (const Frame& f : tool.rotation(st, 360))
    complete = complete || collector.add(compute_survey(f.g, f.h), f.mono_ns) == SweepEvent::complete;
  ASSERT_TRUE(complete);
  const SweepFit f = fit_sweep(collector.sweep(), given(30.0), config.order, {});
  ASSERT_TRUE(f.fit.ok());
  EXPECT_GT(f.before_max_abs_deg, 1.0);  // the bias bends the raw azimuth
  EXPECT_LT(f.fit.residual_rms, 0.05);
  EXPECT_NEAR(angle_diff(f.station_azimuth_deg, 30.0), 0.0, 0.05);
  EXPECT_NEAR(f.station_inclination_deg, 90.0, 1e-6);
  EXPECT_EQ(f.fit.samples, 12u);  // one point per sector
}

}  // namespace
}  // namespace mwd
