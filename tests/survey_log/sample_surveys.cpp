#include "tests/survey_log/sample_surveys.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

namespace mwd::survey_log::testing {

StationSurvey sample_survey(std::uint64_t id) {
  const double k = static_cast<double>(id);
  StationSurvey s;
  s.id = id;
  s.utc_ns = kSampleBaseUtcNs + static_cast<std::int64_t>(id) * 600'000'000'000;
  s.trigger = id % 4 == 2 ? SurveyTrigger::command : SurveyTrigger::still;
  s.md_m = id % 5 == 0 ? std::numeric_limits<double>::quiet_NaN() : 1000.0 + 9.4567 * k;
  s.frames = static_cast<std::uint32_t>(20 + id % 7);
  s.g = Eigen::Vector3d(0.1234567 + 0.001 * k, -0.7654321, 0.6301234);
  s.h = Eigen::Vector3d(12345.678 + k, -23456.789, 34567.891);
  s.inclination_deg = id % 7 == 3 ? 0.2 : 10.0 + 2.5 * k + 0.0123456;
  s.azimuth_defined = id % 7 != 3;
  s.azimuth_raw_deg = 30.0 + 0.25 * k + 0.98765;
  s.azimuth_vector_deg = id % 5 == 0 ? std::numeric_limits<double>::quiet_NaN() : 29.5 + 0.25 * k + 0.11111;
  s.azimuth_compensated_deg = 29.6 + 0.25 * k + 0.22222;
  s.azimuth_true_deg = s.azimuth_compensated_deg + 1.43333;
  s.azimuth_grid_deg = s.azimuth_true_deg - 0.61234;
  s.toolface_deg = std::fmod(37.0 * k + 0.05, 360.0);
  s.toolface_kind = s.inclination_deg < 5.0 ? ToolfaceKind::magnetic : ToolfaceKind::gravity;
  s.total_gravity = 1.0000123 + 0.0000001 * k;
  s.total_field = 50123.456 + k;
  s.dip_deg = 67.12345;
  s.qc.gravity = {true, true, s.total_gravity, 1.0, 0.003};
  if (id % 11 == 10) {
    s.qc = SurveyQc{};  // nothing checked (no reference field configured)
  } else if (id % 3 == 1) {
    s.qc.field = {true, false, 50535.5, 50123.5, 300.0};  // +412 nT
    s.qc.dip = {true, false, 67.9, 67.05, 0.45};          // +0.85 deg
  } else {
    s.qc.field = {true, true, 50130.25, 50123.5, 300.0};
    s.qc.dip = {true, true, 67.1, 67.05, 0.45};
  }
  switch (id % 4) {
    case 0: s.model = CorrectionModel::none; break;
    case 1: s.model = CorrectionModel::polynomial; break;
    case 2: s.model = CorrectionModel::vector; break;
    default: s.model = CorrectionModel::vector_polynomial; break;
  }
  s.fit_id = s.model == CorrectionModel::polynomial || s.model == CorrectionModel::vector_polynomial ? id / 2 + 1 : 0;
  const std::string_view cal = id % 2 ? "MWD-4471-20261217-5E039987" : "config-62d51120";
  std::copy(cal.begin(), cal.end(), s.calibration_id.begin());
  s.temperature_c = id % 2 ? 60.0 + 1.25 * k : std::numeric_limits<double>::quiet_NaN();
  s.calibration_out_of_range = id % 6 == 5;
  s.calibration_expired = id % 8 == 7;
  return s;
}

}  // namespace mwd::survey_log::testing
