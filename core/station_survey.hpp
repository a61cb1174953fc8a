// A station survey: the averaged frame of a still tool (or of the frames
// before a survey command), with every azimuth the daemon knows for it and
// its QC. This is the record the directional driller works with; the
// daemon appends each one to the survey log and sends it as WITS record 07.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include <Eigen/Core>

#include "core/calibration_qc.hpp"
#include "core/survey.hpp"

namespace mwd {

// One QC check: the measured value, the reference it is held against, the
// limit on their difference, and whether it could be made at all (no
// reference field configured leaves the field and dip checks unchecked).
struct QcCheck {
  bool checked = false;
  bool pass = true;        // meaningful when checked
  double value = 0.0;      // measured (g, nT or deg)
  double reference = 0.0;  // expected
  double limit = 0.0;      // allowed |value - reference|
  double error() const noexcept { return value - reference; }
};

struct SurveyQc {
  QcCheck gravity;  // |g| against 1 g
  QcCheck field;    // |h - b| against the reference total field (nT)
  QcCheck dip;      // dip of h - b against the reference dip (deg)
  bool pass() const noexcept {
    return (!gravity.checked || gravity.pass) && (!field.checked || field.pass) && (!dip.checked || dip.pass);
  }
};

// Which correction produced the compensated azimuth.
enum class CorrectionModel : std::uint8_t {
  none,               // raw azimuth only
  polynomial,         // the seed's polynomial (fixed or sweep-mean reference)
  vector,             // vector model only (polynomial stale or absent)
  vector_polynomial,  // vector model plus the polynomial fitted at this station
};
const char* to_string(CorrectionModel m) noexcept;

enum class SurveyTrigger : std::uint8_t { still, command };
const char* to_string(SurveyTrigger t) noexcept;

struct StationSurvey {
  std::uint64_t id = 0;     // increments with every survey, survives restarts
  std::int64_t utc_ns = 0;  // time of the last frame averaged
  SurveyTrigger trigger = SurveyTrigger::still;
  double md_m = std::numeric_limits<double>::quiet_NaN();  // measured depth, NaN when not given
  std::uint32_t frames = 0;                                // frames averaged
  Eigen::Vector3d g = Eigen::Vector3d::Zero();             // averaged, calibrated units (g)
  Eigen::Vector3d h = Eigen::Vector3d::Zero();             // averaged, calibrated units (nT)
  double inclination_deg = 0.0;
  bool azimuth_defined = false;
  double azimuth_raw_deg = 0.0;                                          // magnetic, from the raw field
  double azimuth_vector_deg = std::numeric_limits<double>::quiet_NaN();  // magnetic, h - b; NaN without a model
  double azimuth_compensated_deg = 0.0;                                  // magnetic, the best correction available
  double azimuth_true_deg = 0.0;                                         // compensated, to true north
  double azimuth_grid_deg = 0.0;                                         // compensated, to grid north
  double toolface_deg = 0.0;
  ToolfaceKind toolface_kind = ToolfaceKind::gravity;
  double total_gravity = 0.0;  // g
  double total_field = 0.0;    // nT, of h - b when a vector model is used
  double dip_deg = 0.0;        // of h - b when a vector model is used
  SurveyQc qc;
  CorrectionModel model = CorrectionModel::none;
  std::uint64_t fit_id = 0;  // polynomial in use (0: none)
  // The calibration: the tool's temperature at the survey's last frame (NaN:
  // the link carries none), whether it was outside the calibrated range or
  // past the valid-until day, and the calibration's id (NUL-terminated; set
  // by whoever applied the calibration, the daemon's frame stage).
  double temperature_c = std::numeric_limits<double>::quiet_NaN();
  bool calibration_out_of_range = false;
  bool calibration_expired = false;
  std::array<char, kMaxCalibrationIdLength + 1> calibration_id{};
  std::string_view calibration() const noexcept { return calibration_id.data(); }
};

}  // namespace mwd
