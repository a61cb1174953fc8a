#include "core/survey_qc.hpp"

#include <cmath>

namespace mwd {

std::optional<ConfigProblem> QcLimits::check() const noexcept {
  if (auto p = check_range(Setting::qc_gravity_reference_g, gravity_reference_g, 0.5, 2.0, Ends::open)) return p;
  if (auto p = check_range(Setting::qc_gravity_tolerance_g, gravity_tolerance_g, 0.0, 0.5, Ends::open)) return p;
  if (auto p = check_range(Setting::qc_field_tolerance_nt, field_tolerance_nt, 0.0, 100000.0, Ends::open)) return p;
  return check_range(Setting::qc_dip_tolerance_deg, dip_tolerance_deg, 0.0, 90.0, Ends::open);
}

void QcLimits::validate() const { throw_if(check()); }

namespace {
QcCheck check(double value, double reference, double limit) noexcept {
  QcCheck c;
  c.checked = true;
  c.value = value;
  c.reference = reference;
  c.limit = limit;
  // A NaN value fails: a check that cannot be made on a bad reading is not a pass.
  c.pass = std::abs(value - reference) <= limit;
  return c;
}
}  // namespace

SurveyQc check_survey_qc(double total_gravity_g, double total_field_nt, double dip_deg,
                         const std::optional<EarthField>& reference, const QcLimits& limits) noexcept {
  SurveyQc qc;
  qc.gravity = check(total_gravity_g, limits.gravity_reference_g, limits.gravity_tolerance_g);
  if (reference) {
    qc.field = check(total_field_nt, reference->total, limits.field_tolerance_nt);
    qc.dip = check(dip_deg, reference->dip_deg, limits.dip_tolerance_deg);
  }
  return qc;
}

}  // namespace mwd
