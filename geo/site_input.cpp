#include "geo/site_input.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <string>

namespace mwd::geo {

namespace {

double decimal_year_of(std::chrono::year_month_day date) {
  using namespace std::chrono;
  const sys_days day{date};
  const sys_days year_start{date.year() / January / 1};
  const double days_in_year = date.year().is_leap() ? 366.0 : 365.0;
  return static_cast<int>(date.year()) + static_cast<double>((day - year_start).count()) / days_in_year;
}

template <typename Int>
bool parse_whole(std::string_view text, Int& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc{} && end == text.data() + text.size();
}

}  // namespace

double parse_field_date(std::string_view text) {
  const std::string quoted = "'" + std::string(text) + "'";
  if (text.size() == 10 && text[4] == '-' && text[7] == '-') {
    int y = 0;
    unsigned m = 0, d = 0;
    if (!parse_whole(text.substr(0, 4), y) || !parse_whole(text.substr(5, 2), m) || !parse_whole(text.substr(8, 2), d))
      throw FieldDateError("date " + quoted + " is not YYYY-MM-DD");
    const std::chrono::year_month_day date{std::chrono::year{y}, std::chrono::month{m}, std::chrono::day{d}};
    if (!date.ok()) throw FieldDateError("date " + quoted + " is not a calendar date");
    return decimal_year_of(date);
  }
  double year = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), year);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(year))
    throw FieldDateError("date " + quoted + " is neither a decimal year (2026.5) nor YYYY-MM-DD");
  if (year < 1900.0 || year > 2100.0) throw FieldDateError("date " + quoted + " is not a year between 1900 and 2100");
  return year;
}

UtmZone parse_utm_zone(std::string_view text, double latitude_deg) {
  UtmZone zone;
  zone.hemisphere = latitude_deg < 0.0 ? Hemisphere::south : Hemisphere::north;
  std::string_view number = text;
  if (!text.empty() && (text.back() == 'N' || text.back() == 'n' || text.back() == 'S' || text.back() == 's')) {
    zone.hemisphere = (text.back() == 'N' || text.back() == 'n') ? Hemisphere::north : Hemisphere::south;
    number.remove_suffix(1);
  }
  if (!parse_whole(number, zone.number) || zone.number < 1 || zone.number > 60)
    throw std::invalid_argument("the UTM zone must be 1..60 with an optional N or S, got '" + std::string(text) + "'");
  return zone;
}

double current_decimal_year() {
  const auto today = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  return decimal_year_of(std::chrono::year_month_day{today});
}

}  // namespace mwd::geo
