#include "core/compensator.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"

namespace mwd {
namespace {

Survey at(double inc, double az, double tf) {
  const SensorReadings r = ideal_readings({inc, az, tf}, {50000.0, 60.0});
  return compute_survey(r.g, r.h);
}

ActiveFit constant_fit(double delta, double inc, double az, bool given) {
  ActiveFit f;
  f.polynomial.order = 1;
  f.polynomial.coefficients[0] = 2.0 * delta;  // a0/2 = delta
  f.station_inclination_deg = inc;
  f.station_azimuth_deg = az;
  f.reference_given = given;
  f.reference_mode = given ? ReferenceMode::fixed : ReferenceMode::sweep_mean;
  return f;
}

TEST(Compensator, NoFitPassesTheRawAzimuthThrough) {
  Compensator c(StationTolerance{});
  const Correction k = c.correct(at(45.0, 100.0, 0.0));
  EXPECT_FALSE(k.has_fit);
  EXPECT_NEAR(k.azimuth_deg, 100.0, 1e-9);
  EXPECT_EQ(k.delta_deg, 0.0);
}

TEST(Compensator, AddsDeltaOfToolfaceAndWraps) {
  Compensator c(StationTolerance{});
  ActiveFit f = constant_fit(0.0, 45.0, 2.0, true);
  f.polynomial.coefficients[1] = 3.0;  // delta = 3 cos(phi)
  ASSERT_EQ(c.install(f), InstallResult::installed);
  const Correction k = c.correct(at(45.0, 359.0, 0.0));
  EXPECT_TRUE(k.has_fit);
  EXPECT_NEAR(k.delta_deg, 3.0, 1e-9);
  EXPECT_NEAR(k.azimuth_deg, 2.0, 1e-9);
  EXPECT_NEAR(c.correct(at(45.0, 359.0, 90.0)).delta_deg, 0.0, 1e-9);
}

TEST(Compensator, StaleWhenTheToolLeavesAndBackWithHysteresis) {
  StationTolerance tol;
  tol.window_frames = 10;
  Compensator c(tol);
  c.install(constant_fit(1.0, 45.0, 101.0, true));  // raw 100 + 1 = station 101
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(c.correct(at(45.0, 100.0, i * 36.0)).stale);
  // 4 deg of azimuth: inside the 5 deg tolerance.
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(c.correct(at(45.0, 104.0, i * 36.0)).stale);
  // 7 deg: stale once the window mean passes 5.
  bool stale = false;
  for (int i = 0; i < 20; ++i) stale = c.correct(at(45.0, 107.0, i * 36.0)).stale;
  EXPECT_TRUE(stale);
  EXPECT_EQ(c.stale_transitions(), 1u);
  // Back to 4 deg off: hysteresis keeps it stale (needs < 2.5).
  for (int i = 0; i < 20; ++i) stale = c.correct(at(45.0, 104.0, i * 36.0)).stale;
  EXPECT_TRUE(stale);
  for (int i = 0; i < 20; ++i) stale = c.correct(at(45.0, 100.5, i * 36.0)).stale;
  EXPECT_FALSE(stale);
  // Inclination alone also counts.
  for (int i = 0; i < 20; ++i) stale = c.correct(at(47.5, 100.0, i * 36.0)).stale;
  EXPECT_TRUE(stale);
  EXPECT_EQ(c.stale_transitions(), 2u);
}

TEST(Compensator, SweepMeanFitNeverReplacesAGivenReferenceFitAtTheSameStation) {
  StationTolerance tol;
  tol.window_frames = 5;
  Compensator c(tol);
  ASSERT_EQ(c.install(constant_fit(1.0, 45.0, 101.0, true)), InstallResult::installed);
  EXPECT_EQ(c.install(constant_fit(0.0, 45.0, 100.0, false)), InstallResult::refused_would_replace_given_reference);
  EXPECT_TRUE(c.fit().reference_given);
  // A new given-reference fit may replace it.
  EXPECT_EQ(c.install(constant_fit(2.0, 45.0, 102.0, true)), InstallResult::installed);
  // Once stale (another station), a sweep-mean fit is welcome.
  for (int i = 0; i < 10; ++i) c.correct(at(60.0, 200.0, i * 72.0));
  ASSERT_TRUE(c.stale());
  EXPECT_EQ(c.install(constant_fit(0.0, 60.0, 200.0, false)), InstallResult::installed);
  EXPECT_FALSE(c.stale());
}

TEST(Compensator, RejectsBadTolerances) {
  StationTolerance t;
  t.window_frames = 0;
  EXPECT_THROW(Compensator{t}, std::invalid_argument);
  t = {};
  t.hysteresis = 1.0;
  EXPECT_THROW(Compensator{t}, std::invalid_argument);
}

}  // namespace
}  // namespace mwd
