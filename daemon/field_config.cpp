#include "daemon/field_config.hpp"

#include <cmath>
#include <cstdio>

#include "core/geomagnetic_model.hpp"
#include "geo/grid_convergence.hpp"
#include "geo/site_input.hpp"
#include "geo/wmm2025_embedded.hpp"

namespace mwd::daemon {

namespace {
std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
}  // namespace

FieldSetup read_field_config(ConfigReader& r, double today_decimal_year) {
  FieldSetup s;
  FieldOverrides overrides;
  double v = 0.0;
  if (r.optional_number("field", "total_nt", 1000.0, 100000.0, v)) overrides.total_nt = v;
  if (r.optional_number("field", "dip_deg", -89.9, 89.9, v)) overrides.dip_deg = v;
  if (r.optional_number("field", "declination_deg", -180.0, 180.0, v)) overrides.declination_deg = v;
  double lat = 0.0, lon = 0.0;
  const bool has_lat = r.optional_number("field", "latitude_deg", -90.0, 90.0, lat);
  const bool has_lon = r.optional_number("field", "longitude_deg", -180.0, 360.0, lon);
  const double height_km = r.number("field", "height_km", 0.0, -10.0, 100.0);
  const std::string date = r.string("field", "date", "");
  const std::string zone_text = r.string("field", "utm_zone", "");

  if (has_lat != has_lon)
    r.fail("field", has_lat ? "longitude_deg" : "latitude_deg",
           "latitude_deg and longitude_deg go together (the rig's position for the WMM2025)");
  if (!date.empty() && !has_lat) r.fail("field", "date", "a date needs the rig's latitude_deg and longitude_deg");

  if (has_lat) {
    s.configured = true;
    s.uses_model = true;
    try {
      s.decimal_year = date.empty() ? today_decimal_year : geo::parse_field_date(date);
      // "Today" is part of the configuration in force: a replay of this run
      // must evaluate the model for the same date.
      if (date.empty()) r.set_resolved("field", "date", format("%.17g", s.decimal_year));
    } catch (const geo::FieldDateError& e) {
      r.fail("field", "date", e.what());
    }
    try {
      static const GeomagneticModel model = parse_wmm_coefficients(geo::wmm2025_cof_text());
      const GeomagneticField f = evaluate_geomagnetic_field(model, {lat, lon, height_km}, s.decimal_year);
      s.reference = apply_field_overrides(f, overrides);
      s.warning = f.warning;
    } catch (const GeomagneticModelError& e) {
      r.fail("field", "latitude_deg", e.what());
    }
  } else if (overrides.total_nt || overrides.dip_deg) {
    if (!overrides.total_nt || !overrides.dip_deg)
      r.fail("field", overrides.total_nt ? "dip_deg" : "total_nt",
             "without the rig's position (latitude_deg, longitude_deg) both total_nt and dip_deg must be given");
    s.configured = true;
    s.reference.total_nt = *overrides.total_nt;
    s.reference.dip_deg = *overrides.dip_deg;
    s.reference.total_source = s.reference.dip_source = FieldValueSource::configured;
    if (overrides.declination_deg) {
      s.reference.declination_deg = *overrides.declination_deg;
      s.reference.declination_source = FieldValueSource::configured;
    }
  } else if (overrides.declination_deg) {
    r.fail("field", "declination_deg",
           "give the declination in [north] declination_deg when there is no reference field");
  }

  if (!zone_text.empty()) {
    if (!has_lat) r.fail("field", "utm_zone", "grid convergence needs the rig's latitude_deg and longitude_deg");
    try {
      const geo::UtmZone zone = geo::parse_utm_zone(zone_text, lat);
      s.grid_convergence_deg = geo::utm_grid_convergence_deg(lat, lon, zone);
      s.utm_zone = std::to_string(zone.number) + (zone.hemisphere == geo::Hemisphere::north ? "N" : "S");
    } catch (const std::invalid_argument& e) {
      r.fail("field", "utm_zone", e.what());
    }
  }

  if (s.configured) {
    s.summary = "reference field " + format("%.1f", s.reference.total_nt) + " nT (" +
                to_string(s.reference.total_source) + "), dip " + format("%.3f", s.reference.dip_deg) + " deg (" +
                to_string(s.reference.dip_source) + ")";
    if (s.uses_model || s.reference.declination_source == FieldValueSource::configured)
      s.summary += ", declination " + format("%.3f", s.reference.declination_deg) + " deg (" +
                   to_string(s.reference.declination_source) + ")";
    if (s.uses_model)
      s.summary +=
          ", WMM2025 at " + format("%.5f", lat) + "," + format("%.5f", lon) + " for " + format("%.3f", s.decimal_year);
  }
  if (s.grid_convergence_deg)
    s.summary += (s.summary.empty() ? "" : ", ") + std::string("grid convergence ") +
                 format("%.4f", *s.grid_convergence_deg) + " deg (UTM " + s.utm_zone + ")";
  return s;
}

const char* field_key_of(const FieldSetup& s, FieldValue v) noexcept {
  const auto given = [](FieldValueSource source, const char* key) {
    return source == FieldValueSource::configured ? key : "latitude_deg";
  };
  switch (v) {
    case FieldValue::total: return given(s.reference.total_source, "total_nt");
    case FieldValue::dip: return given(s.reference.dip_source, "dip_deg");
    case FieldValue::declination: return given(s.reference.declination_source, "declination_deg");
    case FieldValue::grid_convergence: return "utm_zone";
  }
  return "latitude_deg";
}

}  // namespace mwd::daemon
