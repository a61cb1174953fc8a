// mwdctl's wellpath options (--wellpath FILE, --tie-in, --vs-azimuth, --units,
// --north), which override the file's [wellpath] table (daemon/base/wellpath_config.hpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "daemon/base/wellpath_config.hpp"
#include "survey_log/survey_listing.hpp"
#include "tools/cli/cli_args.hpp"

namespace mwd::tools {

// The command-line options, each unset until given.
struct WellpathOptions {
  std::optional<std::string> file;                  // --wellpath FILE
  std::optional<TieIn> tie_in;                      // --tie-in MD,TVD,NORTH,EAST[,INC,AZI]
  std::optional<double> vs_azimuth_deg;             // --vs-azimuth DEG
  std::optional<survey_log::LengthUnit> units;      // --units m|ft
  std::optional<survey_log::NorthReference> north;  // --north true|grid
};

// Takes `option` (just read from args) and its value when it is one of the
// options above; false when it is not. Throws UsageError for a bad value.
bool parse_wellpath_option(std::string_view option, ArgCursor& args, WellpathOptions& o);

// The file's settings (when given) overridden by the options. The file's
// tie-in is in the file's units and is converted when --units differs; a
// --tie-in is in the resulting units. Throws daemon::ConfigError for the file.
survey_log::WellpathSettings resolve_wellpath(const WellpathOptions& o);

}  // namespace mwd::tools
