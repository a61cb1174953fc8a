// Survey geometry from one six-axis frame in the tool frame (see frame.hpp):
// inclination, magnetic azimuth, gravity and magnetic toolface, total gravity,
// total field and dip. Formulas follow METHOD.md item 5.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace mwd {

enum class SurveyStatus : std::uint8_t {
  ok,
  gravity_not_finite,  // a NaN or infinite accelerometer value
  field_not_finite,    // a NaN or infinite magnetometer value
  gravity_zero,        // |g| is zero: no direction to compute from
  field_zero,          // |h| is zero
};
const char* to_string(SurveyStatus s) noexcept;

enum class ToolfaceKind : std::uint8_t { gravity, magnetic };
const char* to_string(ToolfaceKind k) noexcept;

struct SurveyLimits {
  // Below this inclination the azimuth is flagged undefined.
  double azimuth_min_inclination_deg = 0.5;
  // Below this inclination the reported toolface is the magnetic one.
  double gravity_toolface_min_inclination_deg = 5.0;
};

struct Survey {
  SurveyStatus status = SurveyStatus::gravity_zero;
  double inclination_deg = 0.0;        // [0, 180]
  double azimuth_deg = 0.0;            // magnetic azimuth from the raw field, [0, 360)
  bool azimuth_defined = false;        // false below the azimuth inclination limit
  double gravity_toolface_deg = 0.0;   // atan2(Gy, -Gx), [0, 360)
  double magnetic_toolface_deg = 0.0;  // atan2(-Hy, Hx), [0, 360)
  double toolface_deg = 0.0;           // the one to use, by inclination
  ToolfaceKind toolface_kind = ToolfaceKind::gravity;
  double total_gravity = 0.0;  // |g|, in the accelerometer's units
  double total_field = 0.0;    // |h|, in the magnetometer's units
  double dip_deg = 0.0;        // asin(g.h / |g||h|), positive down

  bool ok() const noexcept { return status == SurveyStatus::ok; }
};

// No allocation, no exceptions: bad input comes back as a status.
Survey compute_survey(const Eigen::Vector3d& g, const Eigen::Vector3d& h, const SurveyLimits& limits = {}) noexcept;

}  // namespace mwd
