// Text a user gives for a site, shared by mwdctl's options and mwdd's [field]
// configuration: dates for the geomagnetic model and UTM zones.
#pragma once

#include <stdexcept>
#include <string_view>

#include "geo/grid_convergence.hpp"

namespace mwd::geo {

class FieldDateError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "2026.5" or "2026-07-02" to a decimal year; a calendar date counts its day
// as the WMM software does: year + (day_of_year - 1) / days_in_year.
// Throws FieldDateError saying what is wrong with the text.
double parse_field_date(std::string_view text);

// "31", "31N" or "31S"; a bare number takes its hemisphere from the latitude.
// Throws std::invalid_argument.
UtmZone parse_utm_zone(std::string_view text, double latitude_deg);

// Today as a decimal year, from the system clock (UTC).
double current_decimal_year();

}  // namespace mwd::geo
