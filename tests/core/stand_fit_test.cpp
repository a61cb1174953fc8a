// The stand fit against synthetic tools with known truth: scale, bias and
// misalignment that drift linearly with temperature, readings with noise.
#include "core/stand_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "core/angles.hpp"
#include "core/survey.hpp"
#include "tests/support/small_rotation.hpp"

namespace mwd {
namespace {

constexpr double kT0 = 25.0;

// A tool's true calibration, order 1: K(T) = K0 + K1·dt, b(T) = b0 + b1·dt.
struct TrueTool {
  TriadCalibration acc, mag;
};

TrueTool true_tool() {
  TrueTool t;
  t.acc.order = t.mag.order = 1;
  // 16,000 counts per g, scale errors under 1 %, misalignment under 0.5 deg.
  t.acc.matrix[0] = small_rotation(0.3, -0.4, 0.2) * Eigen::Vector3d(1.007, 0.994, 1.003).asDiagonal() / 16000.0;
  t.acc.matrix[1] = t.acc.matrix[0] * -6e-5;           // scale drifts 0.75 % over 25..150 degC
  t.acc.bias[0] = Eigen::Vector3d(64.0, -48.0, 30.0);  // 4, 3 and 1.9 mg
  t.acc.bias[1] = Eigen::Vector3d(0.2, -0.1, 0.15);    // counts per degC
  // 2 counts per nT.
  t.mag.matrix[0] = small_rotation(-0.2, 0.45, -0.3) * Eigen::Vector3d(0.992, 1.008, 1.001).asDiagonal() / 2.0;
  t.mag.matrix[1] = t.mag.matrix[0] * 5e-5;
  t.mag.bias[0] = Eigen::Vector3d(500.0, -350.0, 220.0);  // 250, 175, 110 nT
  t.mag.bias[1] = Eigen::Vector3d(0.8, 0.5, -0.6);
  return t;
}

// What the tool reads for true vectors g and h at temp: raw = K⁻¹·(v + noise) + b.
Eigen::Vector3d reading(const TriadCalibration& t, const Eigen::Vector3d& v, double temp) {
  return t.matrix_at(temp - kT0).inverse() * v + t.bias_at(temp - kT0);
}

std::vector<StandPosition> stand_run(const TrueTool& tool, const StandReference& ref, const std::vector<double>& temps,
                                     int per_temp, double g_noise, double h_noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<StandPosition> out;
  for (double temp : temps) {
    for (int i = 0; i < per_temp; ++i) {
      StandPosition p;
      p.attitude = {5.0 + 170.0 * (i % 6) / 5.0, std::fmod(i * 47.0 + 11.0, 360.0), std::fmod(i * 83.0 + 7.0, 360.0)};
      p.temp_c = temp;
      const SensorReadings v = ideal_readings(p.attitude, ref.field, {}, ref.gravity_g);
      const Eigen::Vector3d gn(unit(rng), unit(rng), unit(rng)), hn(unit(rng), unit(rng), unit(rng));
      p.g_raw = reading(tool.acc, v.g + g_noise * gn, temp);
      p.h_raw = reading(tool.mag, v.h + h_noise * hn, temp);
      out.push_back(p);
    }
  }
  return out;
}

const StandReference kRef{1.0012, {48500.0, 62.0}};

TEST(StandFit, NoiseFreeReadingsGiveTheTrueCalibrationBack) {
  const TrueTool tool = true_tool();
  const StandFit fit = fit_stand(stand_run(tool, kRef, {25.0, 87.5, 150.0}, 12, 0.0, 0.0, 1), kRef, kT0, 1);
  ASSERT_TRUE(fit.ok) << fit.reason;
  for (int k = 0; k <= 1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LT((fit.accelerometer.triad.matrix[i] - tool.acc.matrix[i]).norm(), 1e-9 * tool.acc.matrix[0].norm());
    EXPECT_LT((fit.accelerometer.triad.bias[i] - tool.acc.bias[i]).norm(), 1e-6);
    EXPECT_LT((fit.magnetometer.triad.matrix[i] - tool.mag.matrix[i]).norm(), 1e-9 * tool.mag.matrix[0].norm());
    EXPECT_LT((fit.magnetometer.triad.bias[i] - tool.mag.bias[i]).norm(), 1e-6);
  }
  EXPECT_LT(fit.accelerometer.residual_rms, 1e-9);
  ASSERT_EQ(fit.residuals.size(), 36u);
  for (const PositionResidual& r : fit.residuals) {
    EXPECT_NEAR(r.gravity_g, 0.0, 1e-9);
    EXPECT_NEAR(r.field_nt, 0.0, 1e-5);
    EXPECT_NEAR(r.dip_deg, 0.0, 1e-8);
  }
}

// With the noise (0.5 mg, 20 nT per position), 24 positions at each of
// three temperatures: every parameter within 4 of its reported sigmas of the
// truth (this seed's bound; 96 parameters), and the sigmas at the reference
// temperature below ISCWSA's one-sigma figures.
TEST(StandFit, WithNoiseEveryParameterIsWithinItsSigmasOfTheTruth) {
  const TrueTool tool = true_tool();
  const StandFit fit = fit_stand(stand_run(tool, kRef, {25.0, 87.5, 150.0}, 24, 0.0005, 20.0, 7), kRef, kT0, 1);
  ASSERT_TRUE(fit.ok) << fit.reason;
  const auto within = [](const TriadEstimate& e, const TriadCalibration& truth, const char* name) {
    for (int k = 0; k <= 1; ++k) {
      const auto i = static_cast<std::size_t>(k);
      for (int a = 0; a < 3; ++a) {
        EXPECT_LE(std::abs(e.triad.bias[i](a) - truth.bias[i](a)), 4.0 * e.bias_sigma[i](a)) << name << " b" << k;
        EXPECT_GT(e.bias_sigma[i](a), 0.0);
        for (int c = 0; c < 3; ++c)
          EXPECT_LE(std::abs(e.triad.matrix[i](a, c) - truth.matrix[i](a, c)), 4.0 * e.matrix_sigma[i](a, c))
              << name << " K" << k << "(" << a << "," << c << ")";
      }
    }
  };
  within(fit.accelerometer, tool.acc, "accelerometer");
  within(fit.magnetometer, tool.mag, "magnetometer");
  // Sigmas in physical terms at T0: a bias of sigma counts is K0·sigma in g or
  // nT; a scale's sigma is that of a diagonal of K0 relative to it.
  const double g_ms2 = 9.80665;
  for (int a = 0; a < 3; ++a) {
    const double acc_bias_ms2 = std::abs(tool.acc.matrix[0](a, a)) * fit.accelerometer.bias_sigma[0](a) * g_ms2;
    EXPECT_LT(acc_bias_ms2, 0.004);
    EXPECT_LT(fit.accelerometer.matrix_sigma[0](a, a) / std::abs(tool.acc.matrix[0](a, a)), 0.0005);
    EXPECT_LT(std::abs(tool.mag.matrix[0](a, a)) * fit.magnetometer.bias_sigma[0](a), 70.0);
    EXPECT_LT(fit.magnetometer.matrix_sigma[0](a, a) / std::abs(tool.mag.matrix[0](a, a)), 0.0016);
  }
  // The residuals are those of the noise.
  EXPECT_NEAR(fit.accelerometer.residual_rms, 0.0005, 0.0002);
  EXPECT_NEAR(fit.magnetometer.residual_rms, 20.0, 8.0);
}

// On noise-free frames at random attitudes and temperatures in the range,
// the fitted calibration surveys as the truth does; the raw tool does not.
TEST(StandFit, TheFittedCalibrationSurveysNoiseFreeFramesAccurately) {
  const TrueTool tool = true_tool();
  const StandFit fit = fit_stand(stand_run(tool, kRef, {25.0, 87.5, 150.0}, 24, 0.0005, 20.0, 11), kRef, kT0, 1);
  ASSERT_TRUE(fit.ok) << fit.reason;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> inc(15.0, 120.0), azi(0.0, 360.0), tf(0.0, 360.0), temp(25.0, 150.0);
  double worst_azi = 0.0, worst_inc = 0.0, worst_raw_azi = 0.0;
  for (int i = 0; i < 50; ++i) {
    const Attitude att{inc(rng), azi(rng), tf(rng)};
    const double t = temp(rng);
    const SensorReadings v = ideal_readings(att, kRef.field, {}, kRef.gravity_g);
    const Eigen::Vector3d graw = reading(tool.acc, v.g, t), hraw = reading(tool.mag, v.h, t);
    const Survey s =
        compute_survey(fit.accelerometer.triad.apply(graw, t - kT0), fit.magnetometer.triad.apply(hraw, t - kT0));
    worst_inc = std::max(worst_inc, std::abs(s.inclination_deg - att.inclination_deg));
    worst_azi = std::max(worst_azi, std::abs(angle_diff(s.azimuth_deg, att.azimuth_deg)));
    const Survey r = compute_survey(graw, hraw);
    worst_raw_azi = std::max(worst_raw_azi, std::abs(angle_diff(r.azimuth_deg, att.azimuth_deg)));
  }
  EXPECT_LT(worst_azi, 0.15);
  EXPECT_LT(worst_inc, 0.04);
  EXPECT_GT(worst_raw_azi, 1.0);
}

TEST(StandFit, PositionsThatDoNotDetermineTheModelAreRefusedWithTheReason) {
  const TrueTool tool = true_tool();
  // Too few equations for order 1.
  StandFit fit = fit_stand(stand_run(tool, kRef, {25.0}, 6, 0.0, 0.0, 1), kRef, kT0, 1);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.reason.find("do not determine"), std::string::npos) << fit.reason;
  // One temperature cannot give a slope: rank deficient.
  fit = fit_stand(stand_run(tool, kRef, {60.0}, 24, 0.0, 0.0, 1), kRef, kT0, 1);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.reason.find("accelerometer"), std::string::npos) << fit.reason;
  // Every position at one attitude: the matrix is not determined.
  std::vector<StandPosition> same = stand_run(tool, kRef, {25.0}, 24, 0.0, 0.0, 1);
  for (StandPosition& p : same) {
    p.attitude = same[0].attitude;
    p.g_raw = same[0].g_raw;
    p.h_raw = same[0].h_raw;
  }
  fit = fit_stand(same, kRef, kT0, 0);
  EXPECT_FALSE(fit.ok);
  EXPECT_FALSE(fit_stand(same, kRef, kT0, 4).ok);
  // Order 0 at one temperature is fine.
  fit = fit_stand(stand_run(tool, kRef, {25.0}, 12, 0.0, 0.0, 1), kRef, kT0, 0);
  EXPECT_TRUE(fit.ok) << fit.reason;
}

}  // namespace
}  // namespace mwd
