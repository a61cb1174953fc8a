// mwd-sim's physical model of a downhole tool: where it is (stations, with
// true inclination and azimuth), how it turns (rpm, or stepped toolface),
// the Earth field, a tool-fixed magnetic interference, sensor noise, and the
// integer counts the tool sends. Time is the caller's (seconds since start),
// so the same model drives a live link and a test.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "core/sensor_model.hpp"

namespace mwd::sim {

struct SimStation {
  double inclination_deg = 90.0;
  double azimuth_deg = 30.0;  // true (magnetic) azimuth
  double duration_s = 0.0;    // time at this station; 0 = stay forever
  // Seconds at the end of duration_s during which the tool does not rotate
  // (a station survey: pumps off, pipe still): toolface is frozen at its
  // value when rotation stopped, the sensors keep their noise. The last
  // station, held past its duration, stays still. A station held forever
  // (duration 0) has no end, so no still period; must be <= duration_s.
  double still_s = 0.0;
};

struct ToolModelConfig {
  std::vector<SimStation> stations{SimStation{}};  // visited in order; the last is held
  double rpm = 10.0;                               // continuous rotation; 0 selects stepped toolface
  double step_deg = 30.0;                          // stepped: toolface increment
  double step_dwell_s = 0.5;                       // stepped: time at each step
  double start_toolface_deg = 0.0;
  EarthField field{50000.0, 60.0};      // nT, deg
  MagneticInterference interference{};  // nT, tool frame
  double gravity = 1.0;                 // g
  double counts_per_g = 16384.0;
  double counts_per_nt = 0.4;       // 2 counts per 5 nT
  double gravity_noise_g = 0.0005;  // per-axis sigma
  double field_noise_nt = 20.0;     // per-axis sigma
  std::uint32_t seed = 1;

  void validate() const;  // throws std::invalid_argument naming the setting
};

// Named scenarios: "demo" (paper-like interference at the default scale),
// "paper-exp2" (the paper's experiment 2: I 90, A 30, its scale and an
// interference of the same size, stepped at 30 deg), "multi-station"
// (several stations of varied inclination and azimuth), "well" (the
// multi-station stations, each rotated for 20 s then still for 15 s, as for
// a station survey; the last is held still). Throws std::invalid_argument
// for an unknown name.
ToolModelConfig scenario(std::string_view name);
std::vector<std::string> scenario_names();

struct SimSample {
  Attitude truth;                   // true inclination, azimuth, toolface
  std::size_t station = 0;          // index into stations
  bool still = false;               // in the station's still period (not rotating)
  std::array<std::int16_t, 3> g{};  // counts
  std::array<std::int16_t, 3> h{};  // counts
  bool saturated = false;           // a value was clipped to the int16 range
};

class ToolModel {
 public:
  explicit ToolModel(ToolModelConfig config);  // validates

  Attitude truth_at(double t_s, std::size_t* station = nullptr, bool* still = nullptr) const noexcept;
  SimSample sample(double t_s) noexcept;  // draws noise
  const ToolModelConfig& config() const noexcept { return config_; }

 private:
  ToolModelConfig config_;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace mwd::sim
