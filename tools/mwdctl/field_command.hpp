// `mwdctl field --lat DEG --lon DEG`: the reference field at a site from
// WMM2025 (total field, dip, declination, H, X, Y, Z) and, for a UTM zone,
// the grid convergence.
#pragma once

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/geomagnetic_model.hpp"
#include "geo/grid_convergence.hpp"

namespace mwd::tools {

struct FieldOptions {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_km = 0.0;
  std::optional<double> decimal_year;   // empty: today, from the system clock
  std::optional<geo::UtmZone> utm_zone;
  std::string model_path;               // empty: the copy embedded at build time
  bool json = false;
};

class FieldDateError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "2026.5" or "2026-07-02" to a decimal year; a calendar date counts its day
// as the WMM software does: year + (day_of_year - 1) / days_in_year.
// Throws FieldDateError.
double parse_field_date(std::string_view text);

// "31", "31N" or "31S"; a bare number takes its hemisphere from the latitude.
// Throws std::invalid_argument.
geo::UtmZone parse_utm_zone(std::string_view text, double latitude_deg);

// Today as a decimal year, from the system clock (UTC).
double current_decimal_year();

struct FieldReport {
  GeomagneticModel model;
  GeomagneticField field;
  std::optional<double> grid_convergence_deg;
};

// Throws GeomagneticModelError, geo::GridConvergenceError, std::runtime_error (file).
FieldReport compute_field_report(const FieldOptions& options, double decimal_year);

void print_field_text(std::ostream& out, const FieldReport& report, const FieldOptions& options);
void print_field_json(std::ostream& out, const FieldReport& report, const FieldOptions& options);

// Parses argv after "field"; returns the exit code.
int field_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
