// The [log] level key that mwdd, mwd-web and mwd-uplink share: "error",
// "warning", "notice", "info" (the default) or "debug".
#pragma once

#include "daemon/base/config_reader.hpp"
#include "daemon/base/log.hpp"

namespace mwd::daemon {

// Reads [log] level; ConfigReader::fail names the key for anything else.
log::Level read_log_level(ConfigReader& r);

}  // namespace mwd::daemon
