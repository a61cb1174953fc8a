// The sensor model calibrated = K(T)·(raw − b(T)) against synthetic truth:
// a tool whose sensors read raw = A(T)·v + c(T) (scale, misalignment and
// bias drifting with temperature) is calibrated by inverting that forward
// form, and the calibrated readings give back the true vectors and the true
// attitude; nonsense is refused with its reason.
#include "core/tool_calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"
#include "core/survey.hpp"
#include "tests/support/small_rotation.hpp"

namespace mwd {
namespace {

constexpr double kT0 = 25.0, kTmin = 25.0, kTmax = 150.0;

// An accelerometer of about 16,000 counts per g whose scale drifts linearly
// with temperature (0.008 % per degC) and bias drifts 2 counts per degC.
ForwardTriad accelerometer_truth() {
  ForwardTriad f;
  f.order = 1;
  const Eigen::Vector3d counts_per_g(16000.0 * 1.006, 16000.0 * 0.993, 16000.0 * 1.002);
  f.matrix[0] = counts_per_g.asDiagonal() * small_rotation(0.3, -0.2, 0.4);
  f.matrix[1] = f.matrix[0] * 8e-5;
  f.offset[0] = Eigen::Vector3d(40.0, -25.0, 60.0);
  f.offset[1] = Eigen::Vector3d(2.0, -1.0, 0.5);
  return f;
}

// A fluxgate of 0.5 counts per nT.
ForwardTriad magnetometer_truth() {
  ForwardTriad f;
  f.order = 1;
  const Eigen::Vector3d counts_per_nt(0.5 * 0.992, 0.5 * 1.009, 0.5 * 1.004);
  f.matrix[0] = counts_per_nt.asDiagonal() * small_rotation(-0.4, 0.25, 0.1);
  f.matrix[1] = f.matrix[0] * -6e-5;
  f.offset[0] = Eigen::Vector3d(150.0, -80.0, 30.0);
  f.offset[1] = Eigen::Vector3d(0.4, 0.2, -0.3);
  return f;
}

Eigen::Vector3d forward_reading(const ForwardTriad& f, const Eigen::Vector3d& v, double temp) {
  return f.matrix_at(temp - kT0) * v + f.offset_at(temp - kT0);
}

ToolCalibration calibration_of(const ForwardTriad& acc, const ForwardTriad& mag, int order) {
  ToolCalibration cal;
  cal.id = "test";
  cal.reference_temp_c = kT0;
  cal.temp_min_c = kTmin;
  cal.temp_max_c = kTmax;
  const auto a = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, order);
  const auto m = invert_forward(mag, ForwardAxes::tool, kT0, kTmin, kTmax, order);
  EXPECT_TRUE(a && m);
  cal.accelerometer = a->triad;
  cal.magnetometer = m->triad;
  return cal;
}

TEST(ToolCalibration, AnIdentityCalibrationChangesNothing) {
  const ToolCalibration cal;
  const Eigen::Vector3d raw(0.1, -0.7, 0.6);
  EXPECT_EQ(cal.gravity(raw, 80.0), raw);
  EXPECT_EQ(cal.field(raw, 80.0), raw);
}

TEST(ToolCalibration, ThePolynomialsAreAboutTheReferenceTemperature) {
  TriadCalibration t;
  t.order = 2;
  t.bias[0] = Eigen::Vector3d(1, 2, 3);
  t.bias[1] = Eigen::Vector3d(0.5, 0, 0);
  t.bias[2] = Eigen::Vector3d(0, 0, 0.25);
  t.matrix[1] = Eigen::Matrix3d::Identity() * 0.01;
  EXPECT_EQ(t.bias_at(0.0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(t.bias_at(2.0), Eigen::Vector3d(2, 2, 4));   // 1 + 0.5·2, 3 + 0.25·4
  EXPECT_EQ(t.bias_at(-2.0), Eigen::Vector3d(0, 2, 4));  // 1 − 0.5·2
  EXPECT_NEAR(t.matrix_at(10.0)(0, 0), 1.1, 1e-15);
  EXPECT_EQ(t.apply(Eigen::Vector3d(3, 2, 3), 0.0), Eigen::Vector3d(2, 0, 0));
}

// Order 0: K is exactly A's inverse and b is c; the calibrated reading is the
// true vector to rounding, at any attitude.
TEST(ToolCalibration, InvertingAConstantForwardFormIsExact) {
  ForwardTriad acc = accelerometer_truth(), mag = magnetometer_truth();
  acc.order = 0;
  mag.order = 0;
  const auto inv = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, 0);
  ASSERT_TRUE(inv);
  EXPECT_LT(inv->max_error, 1e-12);
  const ToolCalibration cal = calibration_of(acc, mag, 0);
  const Eigen::Vector3d v(0.3, -0.5, 0.81);
  EXPECT_LT((cal.gravity(forward_reading(acc, v, 90.0), 90.0) - v).norm(), 1e-12);
}

// A forward form that drifts with temperature: K(T) = A(T)^-1 is fitted over
// the range; the calibrated vectors and the attitude come back at every
// temperature in it, far better than uncalibrated.
TEST(ToolCalibration, CalibratedReadingsGiveBackTheAttitudeOverTheTemperatureRange) {
  const ForwardTriad acc = accelerometer_truth(), mag = magnetometer_truth();
  const ToolCalibration cal = calibration_of(acc, mag, 2);
  EXPECT_FALSE(cal.check()) << to_string(*cal.check());
  std::mt19937 rng(1606);
  std::uniform_real_distribution<double> inc(15.0, 110.0), azi(0.0, 360.0), tf(0.0, 360.0), temp(kTmin, kTmax);
  const EarthField earth{50000.0, 65.0};
  double worst_inc = 0.0, worst_azi = 0.0, worst_raw_azi = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Attitude att{inc(rng), azi(rng), tf(rng)};
    const double t = temp(rng);
    const SensorReadings truth = ideal_readings(att, earth);
    const Eigen::Vector3d graw = forward_reading(acc, truth.g, t), hraw = forward_reading(mag, truth.h, t);
    const Eigen::Vector3d g = cal.gravity(graw, t), h = cal.field(hraw, t);
    EXPECT_LT((g - truth.g).norm(), 2e-5) << "g at " << t << " degC";
    EXPECT_LT((h - truth.h).norm(), 2.0) << "h at " << t << " degC";
    const Survey s = compute_survey(g, h);
    worst_inc = std::max(worst_inc, std::abs(s.inclination_deg - att.inclination_deg));
    worst_azi = std::max(worst_azi, std::abs(angle_diff(s.azimuth_deg, att.azimuth_deg)));
    // Uncalibrated, in counts: the same formulas on the raw readings.
    const Survey r = compute_survey(graw - acc.offset_at(t - kT0), hraw - mag.offset_at(t - kT0));
    worst_raw_azi = std::max(worst_raw_azi, std::abs(angle_diff(r.azimuth_deg, att.azimuth_deg)));
  }
  EXPECT_LT(worst_inc, 0.002);
  EXPECT_LT(worst_azi, 0.005);
  EXPECT_GT(worst_raw_azi, 0.5) << "the synthetic errors matter uncalibrated";
}

// A first-order K cannot follow A(T)^-1 exactly (it is not a polynomial):
// the fit's reported error says how far it is, and a higher order is closer.
TEST(ToolCalibration, TheFittedInverseReportsHowCloseItIs) {
  ForwardTriad acc = accelerometer_truth();
  acc.matrix[1] = acc.matrix[0] * 8e-4;  // 10 % over the range: exaggerated, so the orders differ clearly
  const auto o0 = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, 0);
  const auto o1 = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, 1);
  const auto o3 = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, 3);
  ASSERT_TRUE(o0 && o1 && o3);
  EXPECT_GT(o0->max_error, 0.02);
  EXPECT_LT(o1->max_error, o0->max_error / 4);
  EXPECT_LT(o3->max_error, o1->max_error / 4);
  EXPECT_LT(o3->max_error, 1e-4);
}

// A vendor's forward form in the ISCWSA axes (x lateral left, y high side):
// importing it with ForwardAxes::iscwsa gives the tool-frame calibration of
// the same tool, and so the same attitude.
TEST(ToolCalibration, AForwardFormInTheIscwsaAxesGivesTheSameToolFrameCalibration) {
  const ForwardTriad acc = accelerometer_truth();
  Eigen::Matrix3d tool_from_iscwsa;
  tool_from_iscwsa << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  // The same sensors described against ISCWSA-frame vectors: A_isc = A_tool · M.
  ForwardTriad isc = acc;
  for (auto& m : isc.matrix) m = m * tool_from_iscwsa;
  const auto a = invert_forward(acc, ForwardAxes::tool, kT0, kTmin, kTmax, 1);
  const auto b = invert_forward(isc, ForwardAxes::iscwsa, kT0, kTmin, kTmax, 1);
  ASSERT_TRUE(a && b);
  for (int k = 0; k <= 1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((a->triad.matrix[i] - b->triad.matrix[i]).norm(), 1e-12 * a->triad.matrix[0].norm());
    EXPECT_EQ(a->triad.bias[i], b->triad.bias[i]);
  }
}

TEST(ToolCalibration, AnAccelerometerInGPerCountIsWellConditionedThoughItsDeterminantIsTiny) {
  const ToolCalibration cal = calibration_of(accelerometer_truth(), magnetometer_truth(), 1);
  EXPECT_LT(std::abs(cal.accelerometer.matrix[0].determinant()), 1e-11);
  EXPECT_LT(condition_number(cal.accelerometer.matrix[0]), 1.05);
  EXPECT_FALSE(cal.check());
}

TEST(ToolCalibration, NonsenseIsRefusedWithItsReason) {
  const ToolCalibration good = calibration_of(accelerometer_truth(), magnetometer_truth(), 1);
  ASSERT_FALSE(good.check());

  ToolCalibration nan = good;
  nan.magnetometer.bias[1][2] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(nan.check());
  EXPECT_EQ(to_string(*nan.check()), "magnetometer bias[1] is not a finite number");
  EXPECT_THROW(nan.validate(), std::invalid_argument);

  ToolCalibration empty = good;
  empty.temp_max_c = empty.temp_min_c;
  ASSERT_TRUE(empty.check());
  EXPECT_EQ(empty.check()->kind, CalibrationProblem::Kind::empty_range);

  ToolCalibration order = good;
  order.accelerometer.order = 4;
  ASSERT_TRUE(order.check());
  EXPECT_EQ(to_string(*order.check()), "accelerometer temperature order 4 is not between 0 and 3");

  // Sound at the reference temperature, singular inside the range: K's x row
  // shrinks to nothing at 125 degC. The check names where.
  ToolCalibration drift = good;
  drift.accelerometer.matrix[1] = Eigen::Matrix3d::Zero();
  drift.accelerometer.matrix[1].row(0) = -drift.accelerometer.matrix[0].row(0) / 100.0;
  ASSERT_TRUE(drift.check());
  const CalibrationProblem p = *drift.check();
  EXPECT_EQ(p.kind, CalibrationProblem::Kind::badly_conditioned);
  EXPECT_EQ(p.triad, CalibrationProblem::Triad::accelerometer);
  EXPECT_GT(p.temperature_c, kT0);
  EXPECT_LE(p.temperature_c, 125.0);
  EXPECT_GT(p.value, kMaxCalibrationCondition);
  EXPECT_NE(to_string(p).find("accelerometer matrix K is badly conditioned at"), std::string::npos) << to_string(p);
}

TEST(ToolCalibration, AForwardFormThatCannotBeInvertedIsRefused) {
  ForwardTriad singular;
  singular.matrix[0] = Eigen::Matrix3d::Zero();
  singular.matrix[0](0, 0) = 1.0;
  EXPECT_FALSE(invert_forward(singular, ForwardAxes::tool, kT0, kTmin, kTmax, 0));
  EXPECT_FALSE(invert_forward(accelerometer_truth(), ForwardAxes::tool, kT0, 50.0, 50.0, 1))
      << "one temperature fixes no slope";
  EXPECT_FALSE(invert_forward(accelerometer_truth(), ForwardAxes::tool, kT0, kTmin, kTmax, 4));
}

}  // namespace
}  // namespace mwd
