// Survey quality control, as an MWD engineer checks every survey: total
// gravity against 1 g, and total field and dip against the reference field.
// The field checks are made on the corrected field (h - b) when a vector
// model is in force, so a wrong reference, a bad accelerometer scale or a
// new magnet shows up as a failed check with its size.
#pragma once

#include <optional>

#include "core/config_problem.hpp"
#include "core/sensor_model.hpp"
#include "core/station_survey.hpp"

namespace mwd {

struct QcLimits {
  double gravity_reference_g = 1.0;
  double gravity_tolerance_g = 0.003;
  double field_tolerance_nt = 300.0;
  double dip_tolerance_deg = 0.25;

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting
};

// No allocation, no exceptions. Without a reference field the field and dip
// checks are left unchecked.
SurveyQc check_survey_qc(double total_gravity_g, double total_field_nt, double dip_deg,
                         const std::optional<EarthField>& reference, const QcLimits& limits) noexcept;

}  // namespace mwd
