// What is wrong with a core configuration, in core's own terms: which
// setting (named by its member of ProcessorConfig, e.g. "sweep.sectors"), the
// bound it breaks, and the value it has. The check() functions of the
// configuration structs return it; their validate() throws it as
// std::invalid_argument for callers that only need to stop. The daemon's
// configuration layer maps a setting to its TOML key and line
// (daemon/daemon_config.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace mwd {

enum class Setting : std::uint8_t {
  survey_azimuth_min_inclination_deg,
  survey_gravity_toolface_min_inclination_deg,
  sweep_sectors,
  sweep_order,
  sweep_min_samples_per_sector,
  sweep_inclination_tolerance_deg,
  sweep_gravity_tolerance,
  sweep_max_duration_s,
  fit_max_condition,
  max_fit_residual_rms_deg,
  station_inclination_deg,
  station_azimuth_deg,
  station_hysteresis,
  station_window_frames,
  reference_azimuth_deg,
  reference_mode,
  north_declination_deg,
  north_grid_convergence_deg,
  reference_field_total,
  reference_field_dip_deg,
  qc_gravity_reference_g,
  qc_gravity_tolerance_g,
  qc_field_tolerance_nt,
  qc_dip_tolerance_deg,
  vector_max_stations,
  vector_same_station_inclination_deg,
  vector_same_station_azimuth_deg,
  vector_frames_per_sector,
  vector_max_bias_sigma_nt,
  vector_max_azimuth_sigma_deg,
  still_time_s,
  still_max_toolface_change_deg,
  still_gravity_tolerance_g,
  still_max_gravity_axis_change_g,
  still_command_window_s,
  max_frame_rate_hz,
};
inline constexpr int kSettingCount = static_cast<int>(Setting::max_frame_rate_hz) + 1;
// The setting's member path in ProcessorConfig, e.g. "fit_limits.max_condition".
const char* to_string(Setting s) noexcept;

enum class Bound : std::uint8_t {
  range,                  // from lo to hi, either end excluded: "must be in [0, 45)"
  whole_range,            // a whole number from lo to hi: "must be between 3 and 72, got 99"
  at_least,               // lo or more
  positive,               // above zero
  positive_number,        // a finite number above zero
  finite,                 // a finite number
  enough_sectors,         // the order (value) needs lo = 2N+1 sectors; hi is the sectors configured
  needs_reference_field,  // the vector reference mode without a reference field
  needs_vector_model,     // the vector reference mode with the vector model off
};

enum class Ends : std::uint8_t { closed, open, open_low, open_high };  // which ends of a range are excluded

struct ConfigProblem {
  Setting setting = Setting::survey_azimuth_min_inclination_deg;
  Bound bound = Bound::range;
  double value = 0.0;  // the value given
  double lo = 0.0;
  double hi = 0.0;
  Ends ends = Ends::closed;
  const char* unit = nullptr;  // appended to a range ("seconds"), or nullptr
};

// What the bound asks, without the setting: "must be in [0, 45)".
std::string describe(const ConfigProblem& p);
// The setting and the bound: "survey.azimuth_min_inclination_deg must be in [0, 45)".
std::string to_string(const ConfigProblem& p);
// Throws std::invalid_argument(to_string(*p)) when there is a problem.
void throw_if(const std::optional<ConfigProblem>& p);

// The checks the configuration structs are made of; each returns nothing when
// the value is within its bound. A NaN is never within one.
std::optional<ConfigProblem> check_range(Setting s, double value, double lo, double hi, Ends ends,
                                         const char* unit = nullptr) noexcept;
std::optional<ConfigProblem> check_whole_range(Setting s, long long value, long long lo, long long hi) noexcept;
std::optional<ConfigProblem> check_at_least(Setting s, double value, double lo) noexcept;
std::optional<ConfigProblem> check_positive(Setting s, double value) noexcept;
std::optional<ConfigProblem> check_positive_number(Setting s, double value) noexcept;
std::optional<ConfigProblem> check_finite(Setting s, double value) noexcept;

}  // namespace mwd
