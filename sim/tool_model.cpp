#include "sim/tool_model.hpp"

#include <cmath>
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

SimSample ToolModel::sample(double t_s) noexcept {
  SimSample s;
  s.truth = truth_at(t_s, &s.station, &s.still);
  const SensorReadings r = ideal_readings(s.truth, config_.field, config_.interference, config_.gravity);
  for (int i = 0; i < 3; ++i) {
    const double g = r.g[i] + config_.gravity_noise_g * unit_(rng_);
    const double h = r.h[i] + config_.field_noise_nt * unit_(rng_);
    s.g[static_cast<std::size_t>(i)] = to_counts(g * config_.counts_per_g, s.saturated);
    s.h[static_cast<std::size_t>(i)] = to_counts(h * config_.counts_per_nt, s.saturated);
  }
  return s;
}

}  // namespace mwd::sim
