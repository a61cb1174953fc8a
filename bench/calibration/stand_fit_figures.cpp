// The stand fit's figures over simulated stand runs with known truth (a plain
// program printing measured values beside the targets; not a test: it reports
// what each run gives, and its exit status says whether the targets were met).
//
// Each run draws a tool: scale errors up to 1 %, accelerometer bias up to
// 5 mg, magnetometer bias up to 300 nT, misalignment up to 0.5 deg, bias and
// scale drifting linearly over 25..150 degC, each drawn at 0.6 to 1 of its
// bound with a random sign (the hard end of "up to"); each stand position carries
// 0.5 mg and 20 nT of noise. 24 positions at each of 25, 87.5 and 150 degC
// are fitted with order 1, and the fit is judged on:
//   - the parameters against the truth, in units of their reported sigmas;
//   - the reported sigmas at the reference temperature against ISCWSA's
//     one-sigma figures (accelerometer bias 0.004 m/s^2, scale 0.0005;
//     magnetometer bias 70 nT, scale 0.0016);
//   - 50 random attitudes (inclination 15 deg or more) and temperatures in the
//     range, noise-free: azimuth error below 0.15 deg, inclination below 0.04
//     deg, against the uncalibrated tool's error.
// Then the paper's experiment 1: what one rotation about the tool axis can
// and cannot tell about a calibration.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"
#include "core/stand_fit.hpp"
#include "core/survey.hpp"

namespace {

using namespace mwd;

constexpr double kT0 = 87.5;  // the reference: the runs' mean temperature
constexpr double kG = 9.80665;
constexpr double kAccCountsPerG = 16000.0;
constexpr double kMagNtPerCount = 2.0;
const EarthField kField{48500.0, 62.0};

struct Tool {
  TriadCalibration acc, mag;
};

// A signed fraction of a bound, 0.6 to 1 of it: the truth is drawn near the
// issue's bounds ("up to"), not spread below them, so the runs are the hard ones.
double near_bound(std::mt19937& rng) {
  std::uniform_real_distribution<double> mag(0.6, 1.0);
  return (rng() & 1u ? 1.0 : -1.0) * mag(rng);
}

Eigen::Matrix3d misalignment(std::mt19937& rng, double max_deg) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A random rotation up to max_deg, and non-orthogonality (each axis tilted
  // by up to a fifth of it) on top.
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const double angle = deg_to_rad(max_deg) * std::abs(near_bound(rng));
  Eigen::Matrix3d skew = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) skew(i, j) = deg_to_rad(max_deg / 5.0) * u(rng);
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix() * skew;
}

// K(T) = K0 (1 + s dt) per axis, b(T) = b0 + b1 dt: linear in T about kT0.
TriadCalibration triad(std::mt19937& rng, double units_per_count, double max_bias_units, double max_bias_drift_units) {
  const auto u = [&rng] { return near_bound(rng); };
  TriadCalibration t;
  t.order = 1;
  const Eigen::Vector3d scale(1.0 + 0.01 * u(), 1.0 + 0.01 * u(), 1.0 + 0.01 * u());
  t.matrix[0] = misalignment(rng, 0.5) * scale.asDiagonal() * units_per_count;
  // Scale drift: up to 0.5 % over the 125 degC range.
  const Eigen::Vector3d drift(0.005 * u() / 125.0, 0.005 * u() / 125.0, 0.005 * u() / 125.0);
  t.matrix[1] = t.matrix[0] * drift.asDiagonal();
  for (int a = 0; a < 3; ++a) {
    t.bias[0](a) = max_bias_units * u() / units_per_count;
    t.bias[1](a) = max_bias_drift_units * u() / 125.0 / units_per_count;
  }
  return t;
}

Tool draw_tool(std::mt19937& rng) {
  return {triad(rng, 1.0 / kAccCountsPerG, 0.005, 0.002), triad(rng, kMagNtPerCount, 300.0, 100.0)};
}

Eigen::Vector3d reading(const TriadCalibration& t, const Eigen::Vector3d& v, double temp) {
  return t.matrix_at(temp - kT0).inverse() * v + t.bias_at(temp - kT0);
}

std::vector<StandPosition> stand_run(const Tool& tool, std::mt19937& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<StandPosition> out;
  for (const double temp : {25.0, 87.5, 150.0}) {
    for (int i = 0; i < 24; ++i) {
      StandPosition p;
      p.attitude = {5.0 + 170.0 * (i % 6) / 5.0, std::fmod(i * 47.0 + 11.0, 360.0), std::fmod(i * 83.0 + 7.0, 360.0)};
      p.temp_c = temp;
      const SensorReadings v = ideal_readings(p.attitude, kField);
      p.g_raw = reading(tool.acc, v.g + 0.0005 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), temp);
      p.h_raw = reading(tool.mag, v.h + 20.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), temp);
      out.push_back(p);
    }
  }
  return out;
}

struct RunFigures {
  bool ok = false;
  double worst_sigmas = 0.0;  // the largest |estimate − truth| / sigma
  int beyond_3_sigma = 0;     // of the parameters
  int parameters = 0;
  double acc_bias_sigma_ms2 = 0.0, acc_scale_sigma = 0.0, mag_bias_sigma_nt = 0.0, mag_scale_sigma = 0.0;
  double azimuth_err = 0.0, inclination_err = 0.0, raw_azimuth_err = 0.0;
};

void compare(const TriadEstimate& e, const TriadCalibration& truth, RunFigures& f) {
  const auto note = [&f](double err, double sigma) {
    const double s = std::abs(err) / sigma;
    f.worst_sigmas = std::max(f.worst_sigmas, s);
    f.beyond_3_sigma += s > 3.0;
    ++f.parameters;
  };
  for (std::size_t k = 0; k <= 1; ++k)
    for (int a = 0; a < 3; ++a) {
      note(e.triad.bias[k](a) - truth.bias[k](a), e.bias_sigma[k](a));
      for (int c = 0; c < 3; ++c) note(e.triad.matrix[k](a, c) - truth.matrix[k](a, c), e.matrix_sigma[k](a, c));
    }
}

RunFigures run_once(unsigned seed) {
  std::mt19937 rng(seed);
  const Tool tool = draw_tool(rng);
  RunFigures f;
  const StandFit fit = fit_stand(stand_run(tool, rng), {1.0, kField}, kT0, 1);
  if (!fit.ok) {
    std::printf("run %u: the fit was refused: %s\n", seed, fit.reason.c_str());
    return f;
  }
  f.ok = true;
  compare(fit.accelerometer, tool.acc, f);
  compare(fit.magnetometer, tool.mag, f);
  for (int a = 0; a < 3; ++a) {
    const double acc_units = std::abs(tool.acc.matrix[0](a, a));
    const double mag_units = std::abs(tool.mag.matrix[0](a, a));
    f.acc_bias_sigma_ms2 = std::max(f.acc_bias_sigma_ms2, acc_units * fit.accelerometer.bias_sigma[0](a) * kG);
    f.acc_scale_sigma = std::max(f.acc_scale_sigma, fit.accelerometer.matrix_sigma[0](a, a) / acc_units);
    f.mag_bias_sigma_nt = std::max(f.mag_bias_sigma_nt, mag_units * fit.magnetometer.bias_sigma[0](a));
    f.mag_scale_sigma = std::max(f.mag_scale_sigma, fit.magnetometer.matrix_sigma[0](a, a) / mag_units);
  }
  std::uniform_real_distribution<double> inc(15.0, 120.0), azi(0.0, 360.0), tf(0.0, 360.0), temp(25.0, 150.0);
  for (int i = 0; i < 50; ++i) {
    const Attitude att{inc(rng), azi(rng), tf(rng)};
    const double t = temp(rng);
    const SensorReadings v = ideal_readings(att, kField);
    const Eigen::Vector3d graw = reading(tool.acc, v.g, t), hraw = reading(tool.mag, v.h, t);
    const Survey s =
        compute_survey(fit.accelerometer.triad.apply(graw, t - kT0), fit.magnetometer.triad.apply(hraw, t - kT0));
    f.azimuth_err = std::max(f.azimuth_err, std::abs(angle_diff(s.azimuth_deg, att.azimuth_deg)));
    f.inclination_err = std::max(f.inclination_err, std::abs(s.inclination_deg - att.inclination_deg));
    // Uncalibrated: the counts with the nominal scale only.
    const Survey r = compute_survey(graw, hraw);
    f.raw_azimuth_err = std::max(f.raw_azimuth_err, std::abs(angle_diff(r.azimuth_deg, att.azimuth_deg)));
  }
  return f;
}

// The paper's experiment 1 in these terms: a single rotation about the tool
// axis at one attitude. Which parameters does it determine?
void single_rotation(std::mt19937& rng) {
  const Tool tool = draw_tool(rng);
  std::vector<StandPosition> positions;
  for (int i = 0; i < 36; ++i) {
    StandPosition p;
    p.attitude = {9.0, 30.0, 10.0 * i};  // the experiment's I and A; toolface all round
    p.temp_c = kT0;
    const SensorReadings v = ideal_readings(p.attitude, kField);
    p.g_raw = reading(tool.acc, v.g, kT0);
    p.h_raw = reading(tool.mag, v.h, kT0);
    positions.push_back(p);
  }
  const StandFit fit = fit_stand(positions, {1.0, kField}, kT0, 0);
  std::printf("\nthe paper's experiment 1: one rotation about the tool axis (I = 9, A = 30, toolface 0..350 deg):\n");
  std::printf("  the full model (12 parameters per triad, order 0): %s\n",
              fit.ok ? "determined (unexpected)" : fit.reason.c_str());
  std::printf(
      "  a rotation about z moves x and y through a circle and leaves z fixed: the x-y biases and the x-y\n"
      "  block of K (scale and non-orthogonality across the axis) are seen; the z bias and the z scale\n"
      "  are confounded (z reads one value all round), and a tilt of the sensor block in the housing is\n"
      "  the same as a different inclination and azimuth: one sweep cannot tell calibration error from\n"
      "  fixed interference, which is why the paper's polynomial fixes azimuth only at its own station.\n");
}

}  // namespace

int main() {
  constexpr int kRuns = 20;
  std::printf(
      "stand fit over %d simulated stand runs (24 positions at each of 25, 87.5, 150 degC, order 1; noise 0.5 mg, "
      "20 nT)\n",
      kRuns);
  std::printf("%4s %8s %6s %12s %10s %10s %10s %9s %9s %9s\n", "run", "worst/s", ">3s", "acc_b_ms2", "acc_scale",
              "mag_b_nT", "mag_scale", "azi_deg", "inc_deg", "raw_azi");
  std::vector<RunFigures> runs;
  int refused = 0;
  for (int r = 1; r <= kRuns; ++r) {
    const RunFigures f = run_once(static_cast<unsigned>(r));
    if (!f.ok) {
      ++refused;
      continue;
    }
    runs.push_back(f);
    std::printf("%4d %8.2f %3d/%-2d %12.5f %10.6f %10.2f %10.6f %9.4f %9.4f %9.2f\n", r, f.worst_sigmas,
                f.beyond_3_sigma, f.parameters, f.acc_bias_sigma_ms2, f.acc_scale_sigma, f.mag_bias_sigma_nt,
                f.mag_scale_sigma, f.azimuth_err, f.inclination_err, f.raw_azimuth_err);
  }
  int beyond = 0, params = 0;
  double acc_b = 0, acc_s = 0, mag_b = 0, mag_s = 0, azi = 0, inc = 0, raw_min = 1e9, raw_max = 0;
  for (const RunFigures& f : runs) {
    beyond += f.beyond_3_sigma;
    params += f.parameters;
    acc_b = std::max(acc_b, f.acc_bias_sigma_ms2);
    acc_s = std::max(acc_s, f.acc_scale_sigma);
    mag_b = std::max(mag_b, f.mag_bias_sigma_nt);
    mag_s = std::max(mag_s, f.mag_scale_sigma);
    azi = std::max(azi, f.azimuth_err);
    inc = std::max(inc, f.inclination_err);
    raw_min = std::min(raw_min, f.raw_azimuth_err);
    raw_max = std::max(raw_max, f.raw_azimuth_err);
  }
  bool all = refused == 0;
  const auto verdict = [&all](bool pass, const char* what) {
    std::printf("%s %s\n", pass ? "PASS" : "FAIL", what);
    all = all && pass;
  };
  std::printf("\n");
  // Within 3 sigma: a Gaussian puts 0.27 % of estimates beyond; the target is
  // met when no more than 1 % are (a fit whose sigmas were too small would put
  // far more there).
  char line[200];
  std::snprintf(line, sizeof line,
                "parameters within 3 reported sigmas of the truth: %d of %d beyond (%.2f %%; at most 1 %%)", beyond,
                params, 100.0 * beyond / std::max(params, 1));
  verdict(params > 0 && beyond * 100 <= params, line);
  std::snprintf(line, sizeof line, "accelerometer bias sigma at T0: worst %.5f m/s^2 (below 0.004)", acc_b);
  verdict(acc_b < 0.004, line);
  std::snprintf(line, sizeof line, "accelerometer scale sigma at T0: worst %.6f (below 0.0005)", acc_s);
  verdict(acc_s < 0.0005, line);
  std::snprintf(line, sizeof line, "magnetometer bias sigma at T0: worst %.2f nT (below 70)", mag_b);
  verdict(mag_b < 70.0, line);
  std::snprintf(line, sizeof line, "magnetometer scale sigma at T0: worst %.6f (below 0.0016)", mag_s);
  verdict(mag_s < 0.0016, line);
  std::snprintf(line, sizeof line,
                "azimuth error at 50 attitudes per run: worst %.4f deg (below 0.15; uncalibrated %.1f..%.1f deg)", azi,
                raw_min, raw_max);
  verdict(azi < 0.15, line);
  std::snprintf(line, sizeof line, "inclination error at 50 attitudes per run: worst %.4f deg (below 0.04)", inc);
  verdict(inc < 0.04, line);
  if (refused) std::printf("FAIL %d runs refused\n", refused);
  std::mt19937 rng(99);
  single_rotation(rng);
  return all ? 0 : 1;
}
