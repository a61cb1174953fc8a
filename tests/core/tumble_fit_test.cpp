// The tumble fit against synthetic tools with known truth. What it can give:
// biases, scales, non-orthogonality, their drift, and the magnetometer's
// alignment to the accelerometer, from magnitude and dip alone. What it
// cannot: a tilt of the sensor block in the housing, which shows up as an
// inclination and azimuth error of its own size.
#include "core/tumble_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/angles.hpp"
#include "core/survey.hpp"
#include "tests/support/small_rotation.hpp"

namespace mwd {
namespace {

constexpr double kT0 = 25.0;
const EarthField kField{48500.0, 63.5};

// A true K0 = R · k · (I + E): R the block's rotation in the tool, E symmetric.
Eigen::Matrix3d true_k0(const Eigen::Matrix3d& rotation, double counts_per_unit, const Eigen::Vector3d& scale,
                        double shear) {
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e.diagonal() = scale;
  e(0, 1) = e(1, 0) = shear;
  e(1, 2) = e(2, 1) = -0.6 * shear;
  return rotation * (Eigen::Matrix3d::Identity() + e) / counts_per_unit;
}

struct TrueTool {
  TriadCalibration acc, mag;
};

// Bias and scale drifting linearly, as the tumble models them.
TrueTool tool(const Eigen::Matrix3d& block_tilt) {
  TrueTool t;
  t.acc.order = t.mag.order = 1;
  t.acc.matrix[0] = true_k0(block_tilt, 16000.0, {0.007, -0.006, 0.003}, 0.0015);
  t.acc.matrix[1] = t.acc.matrix[0] * Eigen::Vector3d(-6e-5, -4e-5, 5e-5).asDiagonal();
  t.acc.bias[0] = Eigen::Vector3d(64.0, -48.0, 30.0);
  t.acc.bias[1] = Eigen::Vector3d(0.2, -0.1, 0.15);
  // The magnetometer turned against the accelerometer by 0.4 deg: the dip sees it.
  t.mag.matrix[0] = true_k0(block_tilt * small_rotation(-0.2, 0.35, -0.25), 2.0, {-0.008, 0.005, 0.002}, -0.002);
  t.mag.matrix[1] = t.mag.matrix[0] * Eigen::Vector3d(5e-5, -3e-5, 4e-5).asDiagonal();
  t.mag.bias[0] = Eigen::Vector3d(500.0, -350.0, 220.0);
  t.mag.bias[1] = Eigen::Vector3d(0.8, 0.5, -0.6);
  return t;
}

// The raw counts a true triad reads for v at dt: raw = K(dt)⁻¹ v + b(dt).
Eigen::Vector3d raw_of(const TriadCalibration& t, const Eigen::Vector3d& v, double dt) {
  return t.matrix_at(dt).inverse() * v + t.bias_at(dt);
}

Attitude random_attitude(std::mt19937& rng, double min_inc = 0.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Attitude a;
  do a.inclination_deg = rad_to_deg(std::acos(1.0 - 2.0 * u(rng)));
  while (a.inclination_deg < min_inc || a.inclination_deg > 180.0 - min_inc);
  a.azimuth_deg = 360.0 * u(rng);
  a.toolface_deg = 360.0 * u(rng);
  return a;
}

std::vector<TumbleReading> tumble(const TrueTool& t, std::mt19937& rng, int per_temperature, double g_noise = 0.0,
                                  double h_noise = 0.0) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<TumbleReading> out;
  for (const double temp : {25.0, 87.5, 150.0})
    for (int i = 0; i < per_temperature; ++i) {
      const SensorReadings v = ideal_readings(random_attitude(rng), kField, MagneticInterference{}, 1.0);
      TumbleReading r;
      r.temp_c = temp;
      r.g_raw = raw_of(t.acc, v.g, temp - kT0) + g_noise * 16000.0 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      r.h_raw = raw_of(t.mag, v.h, temp - kT0) + h_noise * 2.0 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      out.push_back(r);
    }
  return out;
}

struct Errors {
  double azimuth = 0.0, inclination = 0.0, gravity = 0.0;
};

// The calibrated tool against the truth at random attitudes (inclination 15
// deg or more) and temperatures inside the range.
Errors errors(const TrueTool& t, const StandFit& f, std::mt19937& rng) {
  std::uniform_real_distribution<double> temp(25.0, 150.0);
  Errors e;
  for (int i = 0; i < 50; ++i) {
    const Attitude a = random_attitude(rng, 15.0);
    const double dt = temp(rng) - kT0;
    const SensorReadings v = ideal_readings(a, kField, MagneticInterference{}, 1.0);
    const Eigen::Vector3d g = f.accelerometer.triad.apply(raw_of(t.acc, v.g, dt), dt);
    const Eigen::Vector3d h = f.magnetometer.triad.apply(raw_of(t.mag, v.h, dt), dt);
    const Survey s = compute_survey(g, h);
    e.azimuth = std::max(e.azimuth, std::abs(angle_diff(s.azimuth_deg, a.azimuth_deg)));
    e.inclination = std::max(e.inclination, std::abs(s.inclination_deg - a.inclination_deg));
    e.gravity = std::max(e.gravity, std::abs(g.norm() - 1.0));
  }
  return e;
}

TEST(TumbleFit, RecoversAToolWhoseBlockSitsStraight) {
  const TrueTool t = tool(Eigen::Matrix3d::Identity());
  std::mt19937 rng(3);
  const StandFit f = fit_tumble(tumble(t, rng, 16), StandReference{1.0, kField}, kT0, 1);
  ASSERT_TRUE(f.ok) << f.reason;
  EXPECT_EQ(f.accelerometer.rank, f.accelerometer.parameters + f.magnetometer.parameters);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT((f.accelerometer.triad.bias[k] - t.acc.bias[k]).norm(), 1e-3) << k;
    EXPECT_LT((f.magnetometer.triad.bias[k] - t.mag.bias[k]).norm(), 1e-2) << k;
    EXPECT_LT((f.accelerometer.triad.matrix[k] - t.acc.matrix[k]).norm(), 1e-9 * (k ? 1e-2 : 1.0)) << k;
    EXPECT_LT((f.magnetometer.triad.matrix[k] - t.mag.matrix[k]).norm(), 1e-6 * (k ? 1e-2 : 1.0)) << k;
  }
  std::mt19937 check(5);
  const Errors e = errors(t, f, check);
  std::printf("tumble, noise-free: %d iterations, azimuth error %.2g deg, inclination %.2g deg\n",
              f.accelerometer.iterations, e.azimuth, e.inclination);
  EXPECT_LT(e.azimuth, 1e-3);
  EXPECT_LT(e.inclination, 1e-3);
  for (const PositionResidual& r : f.residuals) {
    EXPECT_LT(std::abs(r.gravity_g), 1e-9);
    EXPECT_LT(std::abs(r.dip_deg), 1e-6);
  }
}

TEST(TumbleFit, WithNoiseTheSigmasCoverTheTruth) {
  const TrueTool t = tool(Eigen::Matrix3d::Identity());
  std::mt19937 rng(17);
  const StandFit f = fit_tumble(tumble(t, rng, 24, 0.0005, 20.0), StandReference{1.0, kField}, kT0, 1);
  ASSERT_TRUE(f.ok) << f.reason;
  int beyond = 0, total = 0;
  for (std::size_t k = 0; k < 2; ++k)
    for (int a = 0; a < 3; ++a) {
      total += 2;
      beyond += std::abs(f.accelerometer.triad.bias[k](a) - t.acc.bias[k](a)) > 4 * f.accelerometer.bias_sigma[k](a);
      beyond += std::abs(f.magnetometer.triad.bias[k](a) - t.mag.bias[k](a)) > 4 * f.magnetometer.bias_sigma[k](a);
    }
  EXPECT_LE(beyond, 1) << "of " << total;
  std::mt19937 check(19);
  const Errors e = errors(t, f, check);
  std::printf("tumble, 0.5 mg and 20 nT noise, 72 readings: azimuth error %.3f deg, inclination %.3f deg, |g| %.2g g\n",
              e.azimuth, e.inclination, e.gravity);
  EXPECT_LT(e.azimuth, 0.3);
  EXPECT_LT(e.inclination, 0.05);
  EXPECT_LT(e.gravity, 0.002);
}

// A block tilted 0.5 deg in the housing: every magnitude and the dip still
// fit exactly, but the tool frame is the block's, so the attitude is off by
// about the tilt. This is what a tumble cannot give.
TEST(TumbleFit, CannotSeeTheBlocksTiltInTheHousing) {
  const TrueTool t = tool(small_rotation(0.5, 0.0, 0.0));
  std::mt19937 rng(3);
  const StandFit f = fit_tumble(tumble(t, rng, 16), StandReference{1.0, kField}, kT0, 1);
  ASSERT_TRUE(f.ok) << f.reason;
  for (const PositionResidual& r : f.residuals) {
    EXPECT_LT(std::abs(r.gravity_g), 1e-8);
    EXPECT_LT(std::abs(r.dip_deg), 1e-5);
  }
  std::mt19937 check(5);
  const Errors e = errors(t, f, check);
  std::printf("tumble, block tilted 0.5 deg: inclination error %.3f deg, azimuth %.3f deg\n", e.inclination, e.azimuth);
  EXPECT_LT(e.gravity, 1e-6);
  EXPECT_GT(e.inclination, 0.3) << "the tilt is not seen";
  EXPECT_LT(e.inclination, 0.6);
}

TEST(TumbleFit, RefusesWhatDoesNotDetermineTheModel) {
  const TrueTool t = tool(Eigen::Matrix3d::Identity());
  std::mt19937 rng(3);
  std::vector<TumbleReading> few = tumble(t, rng, 3);
  const StandFit f = fit_tumble(few, StandReference{1.0, kField}, kT0, 1);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.reason.find("unknowns"), std::string::npos) << f.reason;
  // One temperature only, order 1: the drifts are not determined.
  std::vector<TumbleReading> one;
  for (const TumbleReading& r : tumble(t, rng, 20))
    if (r.temp_c == 25.0) one.push_back(r);
  const StandFit g = fit_tumble(one, StandReference{1.0, kField}, kT0, 1);
  EXPECT_FALSE(g.ok);
  EXPECT_NE(g.reason.find("do not determine"), std::string::npos) << g.reason;
  EXPECT_TRUE(fit_tumble(one, StandReference{1.0, kField}, kT0, 0).ok) << "order 0 is determined";
  // All readings at one attitude: no sphere.
  std::vector<TumbleReading> same(30, one.front());
  EXPECT_FALSE(fit_tumble(same, StandReference{1.0, kField}, kT0, 0).ok);
}

}  // namespace
}  // namespace mwd
