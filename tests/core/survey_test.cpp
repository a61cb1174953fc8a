#include "core/survey.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"

namespace mwd {
namespace {

// Known truth from the rotation Rz(A) Ry(I) Rz(phi): every angle comes back.
TEST(Survey, RoundTripsTheAttitudeOverAGrid) {
  const EarthField field{48000.0, 62.0};
  std::size_t checked = 0;
  double worst = 0.0;
  for (double inc : {0.5, 1.0, 3.0, 10.0, 45.0, 89.9, 90.0, 90.1, 135.0, 170.0, 179.5})
    for (double az = 0.0; az < 360.0; az += 7.5)
      for (double tf = 0.0; tf < 360.0; tf += 11.25) {
        const SensorReadings r = ideal_readings({inc, az, tf}, field, {}, 1.0);
        const Survey s = compute_survey(r.g, r.h);
        ASSERT_TRUE(s.ok());
        worst = std::max({worst, std::abs(s.inclination_deg - inc), std::abs(angle_diff(s.azimuth_deg, az)),
                          std::abs(angle_diff(s.gravity_toolface_deg, tf))});
        ASSERT_NEAR(s.inclination_deg, inc, 1e-9) << inc << " " << az << " " << tf;
        ASSERT_NEAR(angle_diff(s.azimuth_deg, az), 0.0, 1e-9) << inc << " " << az << " " << tf;
        ASSERT_NEAR(angle_diff(s.gravity_toolface_deg, tf), 0.0, 1e-9) << inc << " " << az << " " << tf;
        ASSERT_GE(s.azimuth_deg, 0.0);
        ASSERT_LT(s.azimuth_deg, 360.0);
        ++checked;
      }
  EXPECT_GT(checked, 10000u);
  RecordProperty("worst_error_deg", std::to_string(worst));
}

TEST(Survey, WrapsAzimuthJustEitherSideOfNorth) {
  for (double az : {359.999999, 0.0, 0.000001}) {
    const SensorReadings r = ideal_readings({30.0, az, 77.0}, {50000.0, 60.0});
    const Survey s = compute_survey(r.g, r.h);
    EXPECT_NEAR(angle_diff(s.azimuth_deg, az), 0.0, 1e-9);
    EXPECT_LT(s.azimuth_deg, 360.0);
  }
}

TEST(Survey, TotalsAndDip) {
  const SensorReadings r = ideal_readings({35.0, 200.0, 10.0}, {51234.0, 67.5}, {}, 0.998);
  const Survey s = compute_survey(r.g, r.h);
  EXPECT_NEAR(s.total_gravity, 0.998, 1e-12);
  EXPECT_NEAR(s.total_field, 51234.0, 1e-8);
  EXPECT_NEAR(s.dip_deg, 67.5, 1e-9);
}

TEST(Survey, MagneticToolfaceTendsToGravityToolfacePlusAzimuth) {
  for (double inc : {0.01, 0.1}) {
    const SensorReadings r = ideal_readings({inc, 40.0, 100.0}, {50000.0, 60.0});
    const Survey s = compute_survey(r.g, r.h);
    EXPECT_NEAR(angle_diff(s.magnetic_toolface_deg, 140.0), 0.0, 2.0 * inc);
  }
}

TEST(Survey, ToolfaceKindFollowsInclination) {
  const SurveyLimits limits;  // 5 deg
  const SensorReadings low = ideal_readings({3.0, 40.0, 100.0}, {50000.0, 60.0});
  const Survey s_low = compute_survey(low.g, low.h, limits);
  EXPECT_EQ(s_low.toolface_kind, ToolfaceKind::magnetic);
  EXPECT_DOUBLE_EQ(s_low.toolface_deg, s_low.magnetic_toolface_deg);
  const SensorReadings high = ideal_readings({6.0, 40.0, 100.0}, {50000.0, 60.0});
  const Survey s_high = compute_survey(high.g, high.h, limits);
  EXPECT_EQ(s_high.toolface_kind, ToolfaceKind::gravity);
  EXPECT_NEAR(s_high.toolface_deg, 100.0, 1e-9);
  SurveyLimits custom;
  custom.gravity_toolface_min_inclination_deg = 2.0;
  EXPECT_EQ(compute_survey(low.g, low.h, custom).toolface_kind, ToolfaceKind::gravity);
}

TEST(Survey, AzimuthUndefinedNearVertical) {
  SurveyLimits limits;  // 0.5 deg
  const SensorReadings r = ideal_readings({0.3, 40.0, 100.0}, {50000.0, 60.0});
  EXPECT_FALSE(compute_survey(r.g, r.h, limits).azimuth_defined);
  const SensorReadings r2 = ideal_readings({0.7, 40.0, 100.0}, {50000.0, 60.0});
  EXPECT_TRUE(compute_survey(r2.g, r2.h, limits).azimuth_defined);
  limits.azimuth_min_inclination_deg = 1.0;
  EXPECT_FALSE(compute_survey(r2.g, r2.h, limits).azimuth_defined);
  // Exactly vertical: defined nowhere, but no NaN either.
  const Survey v = compute_survey({0, 0, 1}, {20000, 0, 40000});
  EXPECT_TRUE(v.ok());
  EXPECT_FALSE(v.azimuth_defined);
  EXPECT_TRUE(std::isfinite(v.azimuth_deg));
}

TEST(Survey, RejectsDegenerateVectorsWithAReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d g(0, 0, 1), h(20000, 0, 40000);
  EXPECT_EQ(compute_survey({nan, 0, 1}, h).status, SurveyStatus::gravity_not_finite);
  EXPECT_EQ(compute_survey({0, inf, 1}, h).status, SurveyStatus::gravity_not_finite);
  EXPECT_EQ(compute_survey(g, {0, 0, nan}).status, SurveyStatus::field_not_finite);
  EXPECT_EQ(compute_survey(g, {-inf, 0, 0}).status, SurveyStatus::field_not_finite);
  EXPECT_EQ(compute_survey({0, 0, 0}, h).status, SurveyStatus::gravity_zero);
  EXPECT_EQ(compute_survey(g, {0, 0, 0}).status, SurveyStatus::field_zero);
  EXPECT_STREQ(to_string(SurveyStatus::gravity_zero), "accelerometer vector is zero");
  EXPECT_FALSE(compute_survey({0, 0, 0}, h).ok());
}

}  // namespace
}  // namespace mwd
