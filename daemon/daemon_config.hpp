// mwdd's configuration (TOML, /etc/mwdd/mwdd.toml): every key validated,
// unknown keys refused, errors naming file, line, key and reason.
// config/mwdd.toml is the commented reference.
#pragma once

#include <optional>
#include <string>

#include "core/config_problem.hpp"
#include "daemon/base/log.hpp"
#include "daemon/display_server.hpp"
#include "daemon/field_config.hpp"
#include "daemon/pipeline.hpp"
#include "daemon/plc/plc_config.hpp"
#include "daemon/record_config.hpp"
#include "daemon/state_store.hpp"
#include "daemon/wits/wits_output.hpp"
#include "drivers/can/can_config.hpp"
#include "drivers/modbus/rtu_link_config.hpp"
#include "drivers/replay/replay_link.hpp"
#include "drivers/sim/simulated_link.hpp"

namespace mwd::daemon {

enum class LinkKind { can, rtu, sim, replay };

inline constexpr const char* kLiveStateDirectory = "/var/lib/mwdd";
inline constexpr const char* kReplayStateDirectory = "/var/lib/mwdd-replay";  // [link] kind = "replay"

struct DaemonConfig {
  std::string source;  // file name, for messages
  LinkKind link = LinkKind::sim;
  drivers::can::CanLinkConfig can;
  drivers::rtu::RtuLinkConfig rtu;
  drivers::SimulatedLinkConfig sim;
  drivers::ReplayLinkConfig replay;
  // [replay] processing = "recorded": the fit the recording started from
  // (fit.json text, or empty), restored instead of the state directory's.
  std::string replay_start_fit_state;
  PipelineConfig pipeline;
  FieldSetup field;  // the reference field as resolved at start-up
  DisplayConfig display;
  std::string state_directory = "/var/lib/mwdd";
  StatePolicy state;
  WitsConfig wits;
  plc::PlcConfig plc;
  log::Level log_level = log::Level::info;
  double status_interval_s = 1.0;
  RecordConfig record;
  // Every setting as resolved (defaults and the WMM date included), as TOML
  // that loads back to this configuration: what a recording keeps.
  std::string resolved_toml;
  // The bytes of [calibration] file (empty: the inline keys are in force),
  // which a recording keeps beside the configuration.
  std::string calibration_file_text;
};

// Where a core setting (core/config_problem.hpp) is given in mwdd.toml, for
// the messages about it; nothing for a setting the file does not set (it is
// then reported under [processing]). [north] values may come from [field]
// instead: the message then names the [field] key (daemon/field_config.hpp).
struct ConfigKey {
  const char* table;
  const char* key;
};
std::optional<ConfigKey> config_key_of(Setting s) noexcept;

// Throws ConfigError (from daemon/base/config_reader.hpp). today_decimal_year is
// the date the WMM2025 is evaluated for when [field] gives none (default:
// the current date; a replay passes the recording's).
DaemonConfig load_config_file(const std::string& path, std::optional<double> today_decimal_year = std::nullopt);
// calibration_file_text: a recorded configuration's calibration file, used
// instead of reading [calibration] file (which may be gone, or changed).
DaemonConfig load_config_string(std::string_view text, const std::string& name,
                                std::optional<double> today_decimal_year = std::nullopt,
                                const std::string* calibration_file_text = nullptr);

}  // namespace mwd::daemon
