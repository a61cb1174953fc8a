#include "core/survey.hpp"

#include <algorithm>
#include <cmath>

#include "core/angles.hpp"

namespace mwd {

const char* to_string(SurveyStatus s) noexcept {
  switch (s) {
    case SurveyStatus::ok: return "ok";
    case SurveyStatus::gravity_not_finite: return "accelerometer reading is NaN or infinite";
    case SurveyStatus::field_not_finite: return "magnetometer reading is NaN or infinite";
    case SurveyStatus::gravity_zero: return "accelerometer vector is zero";
    case SurveyStatus::field_zero: return "magnetometer vector is zero";
  }
  return "unknown";
}

const char* to_string(ToolfaceKind k) noexcept { return k == ToolfaceKind::gravity ? "gravity" : "magnetic"; }

Survey compute_survey(const Eigen::Vector3d& g, const Eigen::Vector3d& h, const SurveyLimits& limits) noexcept {
  Survey s;
  if (!g.allFinite()) {
    s.status = SurveyStatus::gravity_not_finite;
    return s;
  }
  if (!h.allFinite()) {
    s.status = SurveyStatus::field_not_finite;
    return s;
  }
  const double G = g.norm();
  const double B = h.norm();
  // Anything this small is a dead sensor or an all-zero frame, whatever the units.
  constexpr double kTiny = 1e-12;
  if (!(G > kTiny)) {
    s.status = SurveyStatus::gravity_zero;
    return s;
  }
  if (!(B > kTiny)) {
    s.status = SurveyStatus::field_zero;
    return s;
  }
  s.status = SurveyStatus::ok;
  const double gx = g.x(), gy = g.y(), gz = g.z();
  const double hx = h.x(), hy = h.y(), hz = h.z();
  const double gxy2 = gx * gx + gy * gy;

  s.total_gravity = G;
  s.total_field = B;
  s.inclination_deg = rad_to_deg(std::atan2(std::sqrt(gxy2), gz));
  // The |G| factor in the numerator is easy to lose; METHOD.md item 5.
  s.azimuth_deg = wrap_360(rad_to_deg(std::atan2((gx * hy - gy * hx) * G, hz * gxy2 - gz * (gx * hx + gy * hy))));
  s.azimuth_defined = s.inclination_deg >= limits.azimuth_min_inclination_deg &&
                      s.inclination_deg <= 180.0 - limits.azimuth_min_inclination_deg;
  s.gravity_toolface_deg = wrap_360(rad_to_deg(std::atan2(gy, -gx)));
  s.magnetic_toolface_deg = wrap_360(rad_to_deg(std::atan2(-hy, hx)));
  const bool use_gravity = s.inclination_deg >= limits.gravity_toolface_min_inclination_deg &&
                           s.inclination_deg <= 180.0 - limits.gravity_toolface_min_inclination_deg;
  s.toolface_kind = use_gravity ? ToolfaceKind::gravity : ToolfaceKind::magnetic;
  s.toolface_deg = use_gravity ? s.gravity_toolface_deg : s.magnetic_toolface_deg;
  s.dip_deg = rad_to_deg(std::asin(std::clamp(g.dot(h) / (G * B), -1.0, 1.0)));
  return s;
}

}  // namespace mwd
