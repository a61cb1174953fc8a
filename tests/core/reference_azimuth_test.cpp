#include "core/reference_azimuth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mwd {
namespace {

Sweep sweep_at(double inc, double raw_mean) {
  Sweep s;
  s.sectors = 12;
  s.inclination_deg = inc;
  s.azimuth_raw_mean_deg = raw_mean;
  return s;
}

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

TEST(ReferenceAzimuth, ParsesModeNames) {
  EXPECT_EQ(parse_reference_mode("fixed"), ReferenceMode::fixed);
  EXPECT_EQ(parse_reference_mode("sweep-mean"), ReferenceMode::sweep_mean);
  EXPECT_FALSE(parse_reference_mode("sweep_mean").has_value());
  EXPECT_STREQ(to_string(ReferenceMode::sweep_mean), "sweep-mean");
}

TEST(ReferenceAzimuth, GivenReferenceIsUsedAtItsStation) {
  ReferenceAzimuth r(ReferenceMode::fixed);
  r.give(390.0, kUnknown, 2.0);
  const SweepReference a = r.for_sweep(sweep_at(90.0, 17.0));
  EXPECT_TRUE(a.given);
  EXPECT_EQ(a.mode, ReferenceMode::fixed);
  EXPECT_DOUBLE_EQ(a.azimuth_deg, 30.0);
  // Same station, next sweep: still the given value.
  EXPECT_DOUBLE_EQ(r.for_sweep(sweep_at(90.4, 18.0)).azimuth_deg, 30.0);
}

TEST(ReferenceAzimuth, LapsesWhenTheStationIsLeft) {
  ReferenceAzimuth r(ReferenceMode::fixed);
  r.give(30.0, kUnknown, 2.0);
  r.for_sweep(sweep_at(90.0, 17.0));
  r.station_left();
  const SweepReference b = r.for_sweep(sweep_at(60.0, 123.0));
  EXPECT_FALSE(b.given);
  EXPECT_EQ(b.mode, ReferenceMode::sweep_mean);
  EXPECT_DOUBLE_EQ(b.azimuth_deg, 123.0);
  ASSERT_NE(b.fallback_reason, nullptr);
}

TEST(ReferenceAzimuth, ReferenceGivenAtAnotherInclinationDoesNotApply) {
  ReferenceAzimuth r(ReferenceMode::sweep_mean);
  r.give(30.0, 90.0, 2.0);
  // The tool was moved to 60 deg before the sweep completed.
  const SweepReference b = r.for_sweep(sweep_at(60.0, 123.0));
  EXPECT_FALSE(b.given);
  EXPECT_DOUBLE_EQ(b.azimuth_deg, 123.0);
  EXPECT_FALSE(r.has_given());
}

TEST(ReferenceAzimuth, SweepMeanModeWithoutAGivenValue) {
  ReferenceAzimuth r(ReferenceMode::sweep_mean);
  const SweepReference b = r.for_sweep(sweep_at(45.0, 359.0));
  EXPECT_FALSE(b.given);
  EXPECT_EQ(b.fallback_reason, nullptr);
  EXPECT_DOUBLE_EQ(b.azimuth_deg, 359.0);
}

}  // namespace
}  // namespace mwd
