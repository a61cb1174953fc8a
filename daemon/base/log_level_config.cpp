#include "daemon/base/log_level_config.hpp"

#include <string>

namespace mwd::daemon {

log::Level read_log_level(ConfigReader& r) {
  const std::string level = r.string("log", "level", "info");
  if (level == "error") return log::Level::error;
  if (level == "warning") return log::Level::warning;
  if (level == "notice") return log::Level::notice;
  if (level == "info") return log::Level::info;
  if (level == "debug") return log::Level::debug;
  r.fail("log", "level", "must be error, warning, notice, info or debug");
}

}  // namespace mwd::daemon
