// The reference field a survey is checked against: the model's values, with
// any In-Field Referencing (IFR) value configured for the site taking
// precedence. Each element records where it came from, so a display can say
// "declination from IFR" beside "dip from WMM2025".
#pragma once

#include <optional>

#include "core/geomagnetic_model.hpp"

namespace mwd {

// Values measured on site (IFR); an empty one falls back to the model.
struct FieldOverrides {
  std::optional<double> total_nt;
  std::optional<double> dip_deg;
  std::optional<double> declination_deg;
};

enum class FieldValueSource { model, configured };

inline const char* to_string(FieldValueSource s) noexcept {
  return s == FieldValueSource::configured ? "configured" : "model";
}

struct ReferenceField {
  double total_nt = 0.0;
  double dip_deg = 0.0;
  double declination_deg = 0.0;
  FieldValueSource total_source = FieldValueSource::model;
  FieldValueSource dip_source = FieldValueSource::model;
  FieldValueSource declination_source = FieldValueSource::model;
};

inline ReferenceField apply_field_overrides(const GeomagneticField& model, const FieldOverrides& overrides) noexcept {
  auto pick = [](const std::optional<double>& configured, double modelled, FieldValueSource& source) {
    source = configured ? FieldValueSource::configured : FieldValueSource::model;
    return configured.value_or(modelled);
  };
  ReferenceField reference;
  reference.total_nt = pick(overrides.total_nt, model.total_nt, reference.total_source);
  reference.dip_deg = pick(overrides.dip_deg, model.inclination_deg, reference.dip_source);
  reference.declination_deg = pick(overrides.declination_deg, model.declination_deg, reference.declination_source);
  return reference;
}

}  // namespace mwd
