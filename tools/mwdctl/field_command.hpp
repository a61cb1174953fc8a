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
#include "geo/site_input.hpp"

namespace mwd::tools {

struct FieldOptions {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_km = 0.0;
  std::optional<double> decimal_year;  // empty: today, from the system clock
  std::optional<geo::UtmZone> utm_zone;
  std::string model_path;  // empty: the copy embedded at build time
  bool json = false;
};

// Site text (dates, UTM zones) is parsed by geo/site_input.hpp, shared with mwdd.
using geo::current_decimal_year;
using geo::FieldDateError;
using geo::parse_field_date;
using geo::parse_utm_zone;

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
