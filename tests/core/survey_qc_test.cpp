// Survey QC against readings of known truth (core/sensor_model.hpp): an ideal
// tool in the reference field passes every check; a wrong field, a magnet, a
// wrong accelerometer scale fail the check they should, with its size.
#include "core/survey_qc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "core/sensor_model.hpp"
#include "core/survey.hpp"

namespace mwd {
namespace {

const EarthField kField{50000.0, 60.0};

struct Reading {
  double total_gravity;
  double total_field;
  double dip_deg;
};

Reading read(const Attitude& a, const EarthField& f, const MagneticInterference& m = {}, double gravity = 1.0) {
  const SensorReadings r = ideal_readings(a, f, m, gravity);
  const Survey s = compute_survey(r.g, r.h);
  return {s.total_gravity, s.total_field, s.dip_deg};
}

SurveyQc qc_of(const Reading& r, const std::optional<EarthField>& reference, const QcLimits& limits = {}) {
  return check_survey_qc(r.total_gravity, r.total_field, r.dip_deg, reference, limits);
}

TEST(SurveyQc, AnIdealToolInTheReferenceFieldPassesEveryCheckAtEveryAttitude) {
  for (double inc : {3.0, 30.0, 60.0, 90.0, 135.0})
    for (double az : {0.0, 95.0, 200.0, 330.0})
      for (double tf : {0.0, 140.0, 290.0}) {
        const Reading r = read({inc, az, tf}, kField);
        const SurveyQc qc = qc_of(r, kField);
        ASSERT_TRUE(qc.gravity.checked && qc.field.checked && qc.dip.checked);
        EXPECT_TRUE(qc.pass()) << inc << " " << az << " " << tf;
        EXPECT_NEAR(qc.gravity.value, 1.0, 1e-12);
        EXPECT_NEAR(qc.field.value, kField.total, 1e-6);
        EXPECT_NEAR(qc.dip.value, kField.dip_deg, 1e-9);
      }
}

TEST(SurveyQc, ReportsTheValueTheReferenceAndTheLimit) {
  QcLimits limits;
  limits.field_tolerance_nt = 250.0;
  const SurveyQc qc = qc_of(read({45.0, 10.0, 20.0}, kField), kField, limits);
  EXPECT_DOUBLE_EQ(qc.gravity.reference, limits.gravity_reference_g);
  EXPECT_DOUBLE_EQ(qc.gravity.limit, limits.gravity_tolerance_g);
  EXPECT_DOUBLE_EQ(qc.field.reference, kField.total);
  EXPECT_DOUBLE_EQ(qc.field.limit, 250.0);
  EXPECT_DOUBLE_EQ(qc.dip.reference, kField.dip_deg);
  EXPECT_DOUBLE_EQ(qc.dip.limit, limits.dip_tolerance_deg);
}

TEST(SurveyQc, AWrongReferenceFieldFailsFieldAndDip) {
  // The tool is in a 50,000 nT field dipping 60; the rig's reference says 49,000 and 61.
  const SurveyQc qc = qc_of(read({60.0, 75.0, 10.0}, kField), EarthField{49000.0, 61.0});
  EXPECT_TRUE(qc.gravity.pass);
  EXPECT_FALSE(qc.field.pass);
  EXPECT_NEAR(qc.field.value - qc.field.reference, 1000.0, 1e-6);
  EXPECT_FALSE(qc.dip.pass);
  EXPECT_NEAR(qc.dip.value - qc.dip.reference, -1.0, 1e-9);
  EXPECT_FALSE(qc.pass());
}

TEST(SurveyQc, AnUncorrectedMagnetFailsTheFieldCheck) {
  MagneticInterference magnet;
  magnet.bias = Eigen::Vector3d(0.0, 0.0, 2000.0);  // axial, 4 % of the field
  const Reading r = read({90.0, 0.0, 0.0}, kField, magnet);
  const SurveyQc qc = qc_of(r, kField);
  EXPECT_TRUE(qc.gravity.pass);
  EXPECT_FALSE(qc.field.pass);
  EXPECT_GT(std::abs(qc.field.value - kField.total), 300.0);
}

TEST(SurveyQc, AWrongAccelerometerScaleFailsTheGravityCheck) {
  // 0.5 % scale error: 5 mg, beyond the 3 mg tolerance; 2 mg is within it.
  EXPECT_FALSE(qc_of(read({30.0, 200.0, 45.0}, kField, {}, 1.005), kField).gravity.pass);
  const SurveyQc small = qc_of(read({30.0, 200.0, 45.0}, kField, {}, 1.002), kField);
  EXPECT_TRUE(small.gravity.pass);
  EXPECT_NEAR(small.gravity.value, 1.002, 1e-12);
}

TEST(SurveyQc, TheLimitItselfPassesJustBeyondItFails) {
  QcLimits limits;
  limits.field_tolerance_nt = 100.0;
  EXPECT_TRUE(check_survey_qc(1.0, kField.total + 100.0, kField.dip_deg, kField, limits).field.pass);
  EXPECT_FALSE(check_survey_qc(1.0, kField.total + 100.001, kField.dip_deg, kField, limits).field.pass);
  EXPECT_FALSE(check_survey_qc(1.0, kField.total - 100.001, kField.dip_deg, kField, limits).field.pass);
}

TEST(SurveyQc, WithoutAReferenceFieldOnlyGravityIsChecked) {
  const SurveyQc qc = qc_of(read({45.0, 10.0, 20.0}, EarthField{30000.0, -20.0}), std::nullopt);
  EXPECT_TRUE(qc.gravity.checked);
  EXPECT_FALSE(qc.field.checked);
  EXPECT_FALSE(qc.dip.checked);
  EXPECT_TRUE(qc.pass()) << "unchecked is not a failure";
}

TEST(SurveyQc, ANanReadingFailsRatherThanPasses) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const SurveyQc qc = check_survey_qc(nan, nan, nan, kField, QcLimits{});
  EXPECT_TRUE(qc.gravity.checked);
  EXPECT_FALSE(qc.gravity.pass);
  EXPECT_FALSE(qc.field.pass);
  EXPECT_FALSE(qc.dip.pass);
  EXPECT_FALSE(qc.pass());
}

TEST(QcLimits, DefaultsAreValidAndBadLimitsAreNamed) {
  EXPECT_FALSE(QcLimits{}.check());
  EXPECT_NO_THROW(QcLimits{}.validate());
  struct Bad {
    double QcLimits::*field;
    double value;
    Setting setting;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Bad bad[] = {
      {&QcLimits::gravity_reference_g, 0.5, Setting::qc_gravity_reference_g},
      {&QcLimits::gravity_reference_g, 2.0, Setting::qc_gravity_reference_g},
      {&QcLimits::gravity_tolerance_g, 0.0, Setting::qc_gravity_tolerance_g},
      {&QcLimits::gravity_tolerance_g, nan, Setting::qc_gravity_tolerance_g},
      {&QcLimits::field_tolerance_nt, -1.0, Setting::qc_field_tolerance_nt},
      {&QcLimits::field_tolerance_nt, 100000.0, Setting::qc_field_tolerance_nt},
      {&QcLimits::dip_tolerance_deg, 90.0, Setting::qc_dip_tolerance_deg},
  };
  for (const Bad& b : bad) {
    QcLimits l;
    l.*b.field = b.value;
    const auto problem = l.check();
    ASSERT_TRUE(problem) << to_string(b.setting) << " = " << b.value;
    EXPECT_EQ(problem->setting, b.setting);
    EXPECT_THROW(l.validate(), std::invalid_argument);
  }
}

}  // namespace
}  // namespace mwd
