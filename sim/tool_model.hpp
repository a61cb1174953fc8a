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

// The tool's temperature over a run: start_c, rising (or falling) at
// ramp_c_per_min, held once it reaches end_c: a tool going down a hot hole.
struct SimTemperature {
  double start_c = 25.0;
  double ramp_c_per_min = 0.0;
  double end_c = 25.0;
  double at(double t_s) const noexcept;
};

// One triad's own errors, in the forward form of docs/calibration.md:
//   counts = D(T) · M · v + c(T),  D(T) = counts_per_unit · diag(1 + s + s' · (T − 25 degC)),
//   c(T) = c0 + c' · (T − 25 degC)
// with v the true vector in the tool frame and M the sensor block's
// misalignment (non-orthogonality and tilt in the housing). All zero and M = I:
// a perfect sensor, the default.
struct SimTriadErrors {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();         // c0, counts
  Eigen::Vector3d bias_drift = Eigen::Vector3d::Zero();   // c', counts per degC
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();        // s, fraction (0.01 = +1 %)
  Eigen::Vector3d scale_drift = Eigen::Vector3d::Zero();  // s', fraction per degC
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Identity();
  bool perfect() const noexcept;
};
inline constexpr double kSimErrorReferenceC = 25.0;  // the temperature the drifts are about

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
  SimTemperature temperature;
  SimTriadErrors accelerometer_errors;  // counts are of g
  SimTriadErrors magnetometer_errors;   // counts are of nT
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

// Named sensor errors for both triads: "none" (perfect sensors, the
// default) and "typical" (a tool as it leaves the shop uncalibrated: scale
// errors to 0.8 %, accelerometer bias to 4 mg, magnetometer bias to 250 nT,
// misalignment to 0.4 deg, bias and scale drifting with temperature), at the
// counts per unit of `config`. Throws std::invalid_argument for an unknown name.
void apply_sensor_errors(std::string_view name, ToolModelConfig& config);
std::vector<std::string> scenario_names();

struct SimSample {
  Attitude truth;                   // true inclination, azimuth, toolface
  std::size_t station = 0;          // index into stations
  bool still = false;               // in the station's still period (not rotating)
  std::array<std::int16_t, 3> g{};  // counts
  std::array<std::int16_t, 3> h{};  // counts
  bool saturated = false;           // a value was clipped to the int16 range
  double temperature_c = 25.0;      // the tool's temperature (SimTemperature)
};

class ToolModel {
 public:
  explicit ToolModel(ToolModelConfig config);  // validates

  Attitude truth_at(double t_s, std::size_t* station = nullptr, bool* still = nullptr) const noexcept;
  SimSample sample(double t_s) noexcept;  // draws noise
  const ToolModelConfig& config() const noexcept { return config_; }

  // Stand mode: the tool is held at a known attitude and temperature, as on a
  // calibration stand, until the next hold (or release()); the scenario's
  // stations, rotation and temperature profile are set aside meanwhile.
  void hold(const Attitude& attitude, double temperature_c) noexcept;
  void release() noexcept { held_ = false; }

 private:
  ToolModelConfig config_;
  bool held_ = false;
  Attitude held_attitude_;
  double held_temperature_c_ = 25.0;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace mwd::sim
