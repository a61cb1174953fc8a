#include "tools/mwdctl/wellpath_options.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

namespace mwd::tools {

namespace {

using survey_log::LengthUnit;
using survey_log::NorthReference;
using survey_log::WellpathSettings;

constexpr double kMaxLength = daemon::kMaxWellpathLength;

double to_unit(double v, LengthUnit from, LengthUnit to) {
  if (from == to) return v;
  return from == LengthUnit::foot ? v * survey_log::kMetresPerFoot : v / survey_log::kMetresPerFoot;
}

// One number of a comma-separated option value, strictly parsed and range-checked.
double list_number(std::string_view option, std::string_view field, std::string_view text, double lo, double hi) {
  double d = 0.0;
  const char* first = text.data();
  if (!text.empty() && *first == '+') ++first;
  const auto [p, ec] = std::from_chars(first, text.data() + text.size(), d);
  if (text.empty() || ec != std::errc{} || p != text.data() + text.size() || !std::isfinite(d))
    throw UsageError(std::string(option) + ": " + std::string(field) + " '" + std::string(text) + "' is not a number");
  if (d < lo || d > hi) {
    std::ostringstream m;
    m << option << ": " << field << " must be between " << lo << " and " << hi << ", got " << d;
    throw UsageError(m.str());
  }
  return d;
}

TieIn parse_tie_in(std::string_view option, std::string_view v) {
  std::vector<std::string_view> parts;
  for (std::size_t start = 0;;) {
    const std::size_t comma = v.find(',', start);
    parts.push_back(v.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (parts.size() != 4 && parts.size() != 6)
    throw UsageError(std::string(option) + " needs MD,TVD,NORTH,EAST or MD,TVD,NORTH,EAST,INC,AZI, got '" +
                     std::string(v) + "'");
  TieIn t;
  t.md = list_number(option, "MD", parts[0], -kMaxLength, kMaxLength);
  t.tvd = list_number(option, "TVD", parts[1], -kMaxLength, kMaxLength);
  t.north = list_number(option, "NORTH", parts[2], -kMaxLength, kMaxLength);
  t.east = list_number(option, "EAST", parts[3], -kMaxLength, kMaxLength);
  if (parts.size() == 6) {
    t.inclination_deg = list_number(option, "INC", parts[4], 0.0, 180.0);
    t.azimuth_deg = list_number(option, "AZI", parts[5], 0.0, 360.0);
  }
  return t;
}

}  // namespace

bool parse_wellpath_option(std::string_view option, ArgCursor& args, WellpathOptions& o) {
  if (option == "--wellpath") {
    const std::string_view v = args.value(option);
    if (v.empty()) throw UsageError("--wellpath needs a file");
    o.file = std::string(v);
  } else if (option == "--tie-in") {
    o.tie_in = parse_tie_in(option, args.value(option));
  } else if (option == "--vs-azimuth") {
    const double d = args.number(option);
    if (d < 0.0 || d > 360.0) throw UsageError("--vs-azimuth must be between 0 and 360 degrees");
    o.vs_azimuth_deg = d;
  } else if (option == "--units") {
    const std::string_view v = args.value(option);
    bool ok = true;
    o.units = daemon::parse_length_unit(v, ok);
    if (!ok) throw UsageError("--units must be m or ft, got '" + std::string(v) + "'");
  } else if (option == "--north") {
    const std::string_view v = args.value(option);
    bool ok = true;
    o.north = daemon::parse_north_reference(v, ok);
    if (!ok) throw UsageError("--north must be true or grid, got '" + std::string(v) + "'");
  } else {
    return false;
  }
  return true;
}

WellpathSettings resolve_wellpath(const WellpathOptions& o) {
  WellpathSettings w;
  if (o.file) w = daemon::read_wellpath_file(*o.file);
  if (o.units && *o.units != w.units) {
    TieIn& t = w.tie_in;
    for (double* v : {&t.md, &t.tvd, &t.north, &t.east}) *v = to_unit(*v, w.units, *o.units);
    w.units = *o.units;
  }
  if (o.tie_in) w.tie_in = *o.tie_in;
  if (o.vs_azimuth_deg) w.vs_azimuth_deg = *o.vs_azimuth_deg;
  if (o.north) w.north = *o.north;
  return w;
}

}  // namespace mwd::tools
