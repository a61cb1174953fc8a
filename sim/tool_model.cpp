#include "sim/tool_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <limits>
#include <stdexcept>

#include "core/angles.hpp"

namespace mwd::sim {

void ToolModelConfig::validate() const {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (stations.empty()) fail("at least one station is needed");
  for (const SimStation& s : stations) {
    if (!(s.inclination_deg >= 0.0 && s.inclination_deg <= 180.0)) fail("station inclination must be in [0, 180]");
    if (!std::isfinite(s.azimuth_deg)) fail("station azimuth must be a finite number");
    if (!(s.duration_s >= 0.0)) fail("station duration must be >= 0");
    if (!(s.still_s >= 0.0)) fail("station still time must be >= 0");
    if (s.duration_s > 0.0 && s.still_s > s.duration_s) fail("station still time must not exceed its duration");
  }
  if (!(rpm >= 0.0 && rpm <= 600.0)) fail("rpm must be in [0, 600]");
  if (rpm == 0.0 && !(step_deg > 0.0 && step_deg <= 360.0)) fail("step must be in (0, 360]");
  if (rpm == 0.0 && !(step_dwell_s > 0.0)) fail("step dwell must be positive");
  if (!(field.total > 0.0)) fail("field total must be positive");
  if (!(std::abs(field.dip_deg) <= 90.0)) fail("field dip must be in [-90, 90]");
  if (!(counts_per_g > 0.0) || !(counts_per_nt > 0.0)) fail("scales must be positive");
  if (!(gravity_noise_g >= 0.0) || !(field_noise_nt >= 0.0)) fail("noise must be >= 0");
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(temperature.start_c, -60.0, 250.0) || !in(temperature.end_c, -60.0, 250.0))
    fail("temperatures must be in [-60, 250] degC");
  if (!in(temperature.ramp_c_per_min, -100.0, 100.0)) fail("temperature ramp must be in [-100, 100] degC/min");
  if ((temperature.ramp_c_per_min > 0.0 && temperature.end_c < temperature.start_c) ||
      (temperature.ramp_c_per_min < 0.0 && temperature.end_c > temperature.start_c))
    fail("the temperature's end must lie the way its ramp goes");
  for (const SimTriadErrors* e : {&accelerometer_errors, &magnetometer_errors}) {
    if (!e->bias.allFinite() || !e->bias_drift.allFinite() || !e->misalignment.allFinite())
      fail("sensor errors must be finite");
    if (!(e->scale.cwiseAbs().maxCoeff() < 0.5) || !(e->scale_drift.cwiseAbs().maxCoeff() < 0.01))
      fail("scale errors must be below 50 % and their drift below 1 % per degC");
  }
}

ToolModelConfig scenario(std::string_view name) {
  ToolModelConfig c;
  if (name == "demo") {
    // Paper-like interference (about 15 % of the Earth field, tool-fixed) at
    // the default scale, rotating at 10 rpm at I 90, A 30.
    c.interference.bias = {4000.0, 6200.0, 2000.0};
  } else if (name == "paper-exp2") {
    // The paper's scale: |g| about 805 counts, |h| 371.27 counts (experiment
    // 1's mean field), dip 70.23 deg; the interference found in experiment 2,
    // (28.9, 45.7, 17.9) counts; stepped 0..330 deg in 30 deg steps.
    c.counts_per_g = 805.0;
    c.field = {50000.0, 70.23};
    c.counts_per_nt = 371.27 / 50000.0;
    c.interference.bias = Eigen::Vector3d(28.9, 45.7, 17.9) / c.counts_per_nt;
    c.rpm = 0.0;
    c.step_deg = 30.0;
    c.step_dwell_s = 0.5;
    // One count of noise at this scale, as the real instrument shows.
    c.gravity_noise_g = 0.5 / c.counts_per_g;
    c.field_noise_nt = 0.5 / c.counts_per_nt;
  } else if (name == "multi-station") {
    c.interference.bias = {4000.0, 6200.0, 2000.0};
    c.stations = {{90.0, 30.0, 30.0},  {60.0, 75.0, 30.0},   {30.0, 200.0, 30.0},
                  {15.0, 300.0, 30.0}, {120.0, 150.0, 30.0}, {89.0, 250.0, 0.0}};
  } else if (name == "well") {
    // A well drilled stand by stand: at each of the multi-station stations the
    // tool rotates for 20 s, then is still for 15 s (a survey at the default
    // 10 s still time, with margin). The last station stays still when held.
    c = scenario("multi-station");
    for (SimStation& s : c.stations) {
      s.duration_s = 35.0;
      s.still_s = 15.0;
    }
  } else {
    std::string known;
    for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown scenario '" + std::string(name) + "' (known: " + known + ")");
  }
  return c;
}

std::vector<std::string> scenario_names() { return {"demo", "paper-exp2", "multi-station", "well"}; }

ToolModel::ToolModel(ToolModelConfig config) : config_(std::move(config)), rng_(config_.seed) { config_.validate(); }

Attitude ToolModel::truth_at(double t_s, std::size_t* station, bool* still) const noexcept {
  std::size_t i = 0;
  double t = t_s;
  while (i + 1 < config_.stations.size() && config_.stations[i].duration_s > 0.0 &&
         t >= config_.stations[i].duration_s) {
    t -= config_.stations[i].duration_s;
    ++i;
  }
  if (station) *station = i;
  const SimStation& s = config_.stations[i];
  // Rotation stops still_s before the end of the station: from then on the
  // toolface is the one it had at that moment.
  const bool is_still = s.duration_s > 0.0 && s.still_s > 0.0 && t >= s.duration_s - s.still_s;
  if (is_still) t = s.duration_s - s.still_s;
  if (still) *still = is_still;
  double tf;
  if (config_.rpm > 0.0)
    tf = config_.start_toolface_deg + 6.0 * config_.rpm * t;  // 6 deg/s per rpm
  else
    tf = config_.start_toolface_deg + config_.step_deg * std::floor(t / config_.step_dwell_s);
  return {s.inclination_deg, wrap_360(s.azimuth_deg), wrap_360(tf)};
}

namespace {
std::int16_t to_counts(double v, bool& saturated) noexcept {
  const double r = std::round(v);
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  if (r < lo || r > hi) {
    saturated = true;
    return static_cast<std::int16_t>(r < lo ? lo : hi);
  }
  return static_cast<std::int16_t>(r);
}
}  // namespace

void apply_sensor_errors(std::string_view name, ToolModelConfig& c) {
  if (name == "none") {
    c.accelerometer_errors = SimTriadErrors{};
    c.magnetometer_errors = SimTriadErrors{};
    return;
  }
  if (name != "typical")
    throw std::invalid_argument("unknown sensor errors \"" + std::string(name) + "\" (none, typical)");
  const auto tilt = [](double ax, double ay, double az) {  // small rotations, deg, then a shear
    const double k = std::numbers::pi / 180.0;
    Eigen::Matrix3d m =
        (Eigen::AngleAxisd(az * k, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay * k, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(ax * k, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return m;
  };
  SimTriadErrors& a = c.accelerometer_errors;
  a.bias = Eigen::Vector3d(0.004, -0.0025, 0.003) * c.counts_per_g;          // 4, -2.5, 3 mg
  a.bias_drift = Eigen::Vector3d(1.2e-5, -0.8e-5, 1.0e-5) * c.counts_per_g;  // mg per 100 degC ~ 1
  a.scale = Eigen::Vector3d(0.006, -0.004, 0.008);
  a.scale_drift = Eigen::Vector3d(2e-5, -1.5e-5, 1e-5);
  a.misalignment = tilt(0.25, -0.3, 0.4);
  a.misalignment(0, 1) += 0.002;  // non-orthogonality
  SimTriadErrors& m = c.magnetometer_errors;
  m.bias = Eigen::Vector3d(250.0, -180.0, 120.0) * c.counts_per_nt;
  m.bias_drift = Eigen::Vector3d(0.8, -0.6, 0.5) * c.counts_per_nt;
  m.scale = Eigen::Vector3d(-0.005, 0.007, 0.004);
  m.scale_drift = Eigen::Vector3d(-2e-5, 1.5e-5, 2.5e-5);
  m.misalignment = tilt(-0.35, 0.2, -0.3);
  m.misalignment(1, 2) -= 0.0015;
}

double SimTemperature::at(double t_s) const noexcept {
  const double t = start_c + ramp_c_per_min * t_s / 60.0;
  return ramp_c_per_min >= 0.0 ? std::min(t, end_c) : std::max(t, end_c);
}

bool SimTriadErrors::perfect() const noexcept {
  return bias.isZero(0.0) && bias_drift.isZero(0.0) && scale.isZero(0.0) && scale_drift.isZero(0.0) &&
         misalignment == Eigen::Matrix3d::Identity();
}

namespace {
// The counts a triad reads for the true vector v (with its noise) at temp_c.
Eigen::Vector3d sensed_counts(const SimTriadErrors& e, const Eigen::Vector3d& v, double counts_per_unit,
                              double temp_c) {
  if (e.perfect()) return v * counts_per_unit;  // bit for bit what a perfect sensor always gave
  const double dt = temp_c - kSimErrorReferenceC;
  const Eigen::Vector3d gain = counts_per_unit * (Eigen::Vector3d::Ones() + e.scale + e.scale_drift * dt);
  return gain.asDiagonal() * (e.misalignment * v) + e.bias + e.bias_drift * dt;
}
}  // namespace

void ToolModel::hold(const Attitude& attitude, double temperature_c) noexcept {
  held_ = true;
  held_attitude_ = attitude;
  held_temperature_c_ = temperature_c;
}

SimSample ToolModel::sample(double t_s) noexcept {
  SimSample s;
  if (held_) {
    s.truth = held_attitude_;
    s.still = true;
    s.temperature_c = held_temperature_c_;
  } else {
    s.truth = truth_at(t_s, &s.station, &s.still);
    s.temperature_c = config_.temperature.at(t_s);
  }
  const SensorReadings r = ideal_readings(s.truth, config_.field, config_.interference, config_.gravity);
  Eigen::Vector3d g, h;
  for (int i = 0; i < 3; ++i) {
    g[i] = r.g[i] + config_.gravity_noise_g * unit_(rng_);
    h[i] = r.h[i] + config_.field_noise_nt * unit_(rng_);
  }
  const Eigen::Vector3d gc = sensed_counts(config_.accelerometer_errors, g, config_.counts_per_g, s.temperature_c);
  const Eigen::Vector3d hc = sensed_counts(config_.magnetometer_errors, h, config_.counts_per_nt, s.temperature_c);
  for (int i = 0; i < 3; ++i) {
    s.g[static_cast<std::size_t>(i)] = to_counts(gc[i], s.saturated);
    s.h[static_cast<std::size_t>(i)] = to_counts(hc[i], s.saturated);
  }
  return s;
}

}  // namespace mwd::sim
