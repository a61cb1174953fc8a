// mwd-uplink's configuration (/etc/mwd-uplink/mwd-uplink.toml): read and
// validated like mwdd's (daemon/base/config_reader.hpp): every value typed and
// ranged, unknown tables and keys refused, errors naming the file, line, key
// and reason. The broker password is read here, from its own file, and is
// kept out of every message and status.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/base/log.hpp"

namespace mwd::uplink {

inline constexpr const char* kDefaultConfigPath = "/etc/mwd-uplink/mwd-uplink.toml";
inline constexpr const char* kPasswordCredential = "mwd-uplink-password";  // LoadCredential= name

struct UplinkConfig {
  std::string source;  // the file, for messages

  // [site]: the names in every topic (docs/uplink.md); no default, so that
  // two rigs can never publish under one name by accident.
  std::string rig;
  std::string well;

  // [broker]
  std::string host = "127.0.0.1";
  std::uint16_t port = 1883;  // 8883 by default with [tls]
  std::string client_id;      // default "mwd-uplink-<rig>-<well>"
  int keepalive_s = 30;
  double reconnect_min_s = 1.0;
  double reconnect_max_s = 60.0;
  int max_inflight = 100;       // surveys published and not yet acknowledged
  double ack_timeout_s = 30.0;  // no PUBACK for this long while surveys are in flight: reconnect

  // [tls]: the broker's certificate is checked against ca_file and against
  // [broker] host (its name or IP must be in the certificate).
  bool tls = false;
  std::string ca_file;
  std::string certificate;  // client certificate (optional, with key)
  std::string key;

  // [auth]
  std::string username;
  std::string password_file;  // "" : $CREDENTIALS_DIRECTORY/mwd-uplink-password
  std::string password;       // read at start-up; never logged

  // [display]: mwdd's display socket
  std::string display_socket = "/run/mwdd/display.sock";

  // [state]: holds the cursor
  std::string state_directory = "/var/lib/mwd-uplink";

  // [live]
  double live_rate_hz = 1.0;  // 0: no live values

  // [log]
  daemon::log::Level log_level = daemon::log::Level::info;

  bool loopback_broker() const;
};

// Throws daemon::ConfigError. Reads the password file when a username is given.
UplinkConfig load_uplink_config_file(const std::string& path);
UplinkConfig load_uplink_config_string(const std::string& text, const std::string& name);

// A rig or well name as it may appear in a topic: 1 to 64 of A-Z a-z 0-9 . _ -
// (so no '/', '+', '#', '$', spaces or control characters). "" when valid,
// else the reason.
std::string check_topic_name(const std::string& name);

}  // namespace mwd::uplink
