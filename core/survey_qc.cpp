#include "core/survey_qc.hpp"

#include <cmath>
#include <stdexcept>

namespace mwd {

void QcLimits::validate() const {
  if (!(gravity_reference_g > 0.5 && gravity_reference_g < 2.0))
    throw std::invalid_argument("qc.gravity_reference_g must be in (0.5, 2)");
  if (!(gravity_tolerance_g > 0.0 && gravity_tolerance_g < 0.5))
    throw std::invalid_argument("qc.gravity_tolerance_g must be in (0, 0.5)");
  if (!(field_tolerance_nt > 0.0 && field_tolerance_nt < 100000.0))
    throw std::invalid_argument("qc.field_tolerance_nt must be in (0, 100000)");
  if (!(dip_tolerance_deg > 0.0 && dip_tolerance_deg < 90.0))
    throw std::invalid_argument("qc.dip_tolerance_deg must be in (0, 90)");
}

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
