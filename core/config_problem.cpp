#include "core/config_problem.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mwd {

const char* to_string(Setting s) noexcept {
  switch (s) {
    case Setting::survey_azimuth_min_inclination_deg: return "survey.azimuth_min_inclination_deg";
    case Setting::survey_gravity_toolface_min_inclination_deg: return "survey.gravity_toolface_min_inclination_deg";
    case Setting::sweep_sectors: return "sweep.sectors";
    case Setting::sweep_order: return "sweep.order";
    case Setting::sweep_min_samples_per_sector: return "sweep.min_samples_per_sector";
    case Setting::sweep_inclination_tolerance_deg: return "sweep.inclination_tolerance_deg";
    case Setting::sweep_gravity_tolerance: return "sweep.gravity_tolerance";
    case Setting::sweep_max_duration_s: return "sweep.max_duration_s";
    case Setting::fit_max_condition: return "fit_limits.max_condition";
    case Setting::max_fit_residual_rms_deg: return "max_fit_residual_rms_deg";
    case Setting::station_inclination_deg: return "station.inclination_deg";
    case Setting::station_azimuth_deg: return "station.azimuth_deg";
    case Setting::station_hysteresis: return "station.hysteresis";
    case Setting::station_window_frames: return "station.window_frames";
    case Setting::reference_azimuth_deg: return "reference_azimuth_deg";
    case Setting::reference_mode: return "reference_mode";
    case Setting::north_declination_deg: return "north.declination_deg";
    case Setting::north_grid_convergence_deg: return "north.grid_convergence_deg";
    case Setting::reference_field_total: return "reference_field.total";
    case Setting::reference_field_dip_deg: return "reference_field.dip_deg";
    case Setting::qc_gravity_reference_g: return "qc.gravity_reference_g";
    case Setting::qc_gravity_tolerance_g: return "qc.gravity_tolerance_g";
    case Setting::qc_field_tolerance_nt: return "qc.field_tolerance_nt";
    case Setting::qc_dip_tolerance_deg: return "qc.dip_tolerance_deg";
    case Setting::vector_max_stations: return "vector.max_stations";
    case Setting::vector_same_station_inclination_deg: return "vector.same_station_inclination_deg";
    case Setting::vector_same_station_azimuth_deg: return "vector.same_station_azimuth_deg";
    case Setting::vector_frames_per_sector: return "vector.frames_per_sector";
    case Setting::vector_max_bias_sigma_nt: return "vector.limits.max_bias_sigma_nt";
    case Setting::vector_max_azimuth_sigma_deg: return "vector.limits.max_azimuth_sigma_deg";
    case Setting::still_time_s: return "still.still_time_s";
    case Setting::still_max_toolface_change_deg: return "still.max_toolface_change_deg";
    case Setting::still_gravity_tolerance_g: return "still.gravity_tolerance_g";
    case Setting::still_max_gravity_axis_change_g: return "still.max_gravity_axis_change_g";
    case Setting::still_command_window_s: return "still.command_window_s";
    case Setting::max_frame_rate_hz: return "max_frame_rate_hz";
  }
  return "unknown";
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::optional<ConfigProblem> problem(Setting s, Bound b, double value, double lo = 0.0, double hi = 0.0,
                                     Ends ends = Ends::closed, const char* unit = nullptr) noexcept {
  ConfigProblem p;
  p.setting = s;
  p.bound = b;
  p.value = value;
  p.lo = lo;
  p.hi = hi;
  p.ends = ends;
  p.unit = unit;
  return p;
}

}  // namespace

std::string describe(const ConfigProblem& p) {
  switch (p.bound) {
    case Bound::range: {
      const bool low_open = p.ends == Ends::open || p.ends == Ends::open_low;
      const bool high_open = p.ends == Ends::open || p.ends == Ends::open_high;
      std::string s = std::string("must be in ") + (low_open ? "(" : "[") + number(p.lo) + ", " + number(p.hi) +
                      (high_open ? ")" : "]");
      if (p.unit) s += std::string(" ") + p.unit;
      return s;
    }
    case Bound::whole_range:
      return "must be between " + number(p.lo) + " and " + number(p.hi) + ", got " + number(p.value);
    case Bound::at_least: return "must be at least " + number(p.lo);
    case Bound::positive: return "must be positive";
    case Bound::positive_number: return "must be a positive number";
    case Bound::finite: return "must be a finite number";
    case Bound::enough_sectors:
      return "needs " + number(p.lo) + " sectors (2N+1) for order " + number(p.value) + " but sweep.sectors is " +
             number(p.hi);
    case Bound::needs_reference_field: return "vector needs a reference field";
    case Bound::needs_vector_model: return "vector needs the vector model enabled";
  }
  return "is out of range";
}

std::string to_string(const ConfigProblem& p) { return std::string(to_string(p.setting)) + " " + describe(p); }

void throw_if(const std::optional<ConfigProblem>& p) {
  if (p) throw std::invalid_argument(to_string(*p));
}

std::optional<ConfigProblem> check_range(Setting s, double value, double lo, double hi, Ends ends,
                                         const char* unit) noexcept {
  const bool low_open = ends == Ends::open || ends == Ends::open_low;
  const bool high_open = ends == Ends::open || ends == Ends::open_high;
  const bool above_low = low_open ? value > lo : value >= lo;
  const bool below_high = high_open ? value < hi : value <= hi;
  if (above_low && below_high) return std::nullopt;  // false for a NaN
  return problem(s, Bound::range, value, lo, hi, ends, unit);
}

std::optional<ConfigProblem> check_whole_range(Setting s, long long value, long long lo, long long hi) noexcept {
  if (value >= lo && value <= hi) return std::nullopt;
  return problem(s, Bound::whole_range, static_cast<double>(value), static_cast<double>(lo), static_cast<double>(hi));
}

std::optional<ConfigProblem> check_at_least(Setting s, double value, double lo) noexcept {
  if (value >= lo) return std::nullopt;
  return problem(s, Bound::at_least, value, lo);
}

std::optional<ConfigProblem> check_positive(Setting s, double value) noexcept {
  if (value > 0.0) return std::nullopt;
  return problem(s, Bound::positive, value);
}

std::optional<ConfigProblem> check_positive_number(Setting s, double value) noexcept {
  if (std::isfinite(value) && value > 0.0) return std::nullopt;
  return problem(s, Bound::positive_number, value);
}

std::optional<ConfigProblem> check_finite(Setting s, double value) noexcept {
  if (std::isfinite(value)) return std::nullopt;
  return problem(s, Bound::finite, value);
}

}  // namespace mwd
