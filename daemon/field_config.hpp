// The [field] section: the reference geomagnetic field at the rig, from the
// WMM2025 at the rig's position and date, from values measured on site
// (In-Field Referencing), or both (configured values take precedence), and
// grid convergence for a UTM zone. Resolved once at start-up.
#pragma once

#include <optional>
#include <string>

#include "core/field_overrides.hpp"
#include "core/sensor_model.hpp"
#include "daemon/base/config_reader.hpp"

namespace mwd::daemon {

struct FieldSetup {
  // No reference field: no vector model and no field or dip QC.
  bool configured = false;
  bool uses_model = false;                     // the WMM2025 was evaluated
  double decimal_year = 0.0;                   // the date it was evaluated for
  ReferenceField reference;                    // total (nT), dip, declination and where each came from
  std::optional<double> grid_convergence_deg;  // from the UTM zone, when given
  std::string utm_zone;                        // e.g. "31N", for messages
  std::string warning;                         // e.g. a date outside the model's life; "" when none
  std::string summary;                         // one line for the log at start-up

  EarthField earth_field() const noexcept { return {reference.total_nt, reference.dip_deg}; }
};

// Reads [field]. Throws ConfigError naming the key for a bad value or an
// incomplete site (the model needs latitude and longitude; without them both
// total_nt and dip_deg must be given). today_decimal_year is used when no date is configured.
FieldSetup read_field_config(ConfigReader& r, double today_decimal_year);

// The [field] key a value of the resolved field came from, for a message
// about it: the value's own key when the file gave it, latitude_deg (the
// rig's position) when the WMM2025 did; grid convergence comes from utm_zone.
enum class FieldValue { total, dip, declination, grid_convergence };
const char* field_key_of(const FieldSetup& s, FieldValue v) noexcept;

}  // namespace mwd::daemon
