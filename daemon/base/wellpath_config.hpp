// The wellpath settings of a survey listing as a TOML table (mwd-web's
// configuration file has one; mwdctl's --wellpath FILE names one):
//
//   [wellpath]
//   tie_in_md = 0.0               # tie-in, in `units`; all within +-1e6
//   tie_in_tvd = 0.0
//   tie_in_north = 0.0
//   tie_in_east = 0.0
//   tie_in_inclination_deg = 0.0  # 0..180
//   tie_in_azimuth_deg = 0.0      # 0..360, in the listing's north
//   vs_azimuth_deg = 0.0          # 0..360
//   units = "m"                   # "m" (DLS per 30 m) or "ft" (per 100 ft)
//   north = "true"                # "true" or "grid"
//
// Every key is optional (the defaults are shown). mwdctl's command-line
// options over the same settings are in tools/mwdctl/wellpath_options.hpp.
#pragma once

#include <string>
#include <string_view>

#include "daemon/base/config_reader.hpp"
#include "survey_log/survey_listing.hpp"

namespace mwd::daemon {

// The bound on every tie-in length, in the listing's units.
inline constexpr double kMaxWellpathLength = 1e6;

// "m" or "ft", and "true" or "grid"; ok says whether v was one of them.
survey_log::LengthUnit parse_length_unit(std::string_view v, bool& ok);
survey_log::NorthReference parse_north_reference(std::string_view v, bool& ok);

// Reads the keys of [wellpath] from r (marking them read), with their range
// checks; throws ConfigError naming the file, line and key. The table may be
// absent (all defaults). Unknown keys in [wellpath] are left for r.finish(),
// which refuses them as it does in any other table; a caller that does not
// own the whole file uses read_wellpath_file instead.
survey_log::WellpathSettings read_wellpath_table(ConfigReader& r);

// The file's [wellpath] table, its other tables ignored. Refuses unknown keys
// in [wellpath], and a file without the table (a misspelt table name would
// otherwise pass unnoticed). Throws ConfigError naming the file.
survey_log::WellpathSettings read_wellpath_file(const std::string& path);

}  // namespace mwd::daemon
