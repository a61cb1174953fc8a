#include "uplink/uplink_config.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/host_address.hpp"
#include "daemon/base/log_level_config.hpp"
#include "daemon/base/private_file.hpp"
#include "text/errno_text.hpp"

namespace mwd::uplink {

namespace {

using daemon::ConfigError;
using daemon::ConfigReader;

bool is_host(const std::string& s) { return daemon::is_ip_literal(s) || daemon::is_host_name(s); }

// An MQTT client id: printable ASCII, 1 to 64 bytes (brokers must take 23;
// Mosquitto, EMQX and HiveMQ take far longer ones).
bool is_client_id(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (const char c : s)
    if (c < 0x21 || c > 0x7e) return false;
  return true;
}

void require_readable(ConfigReader& r, const char* table, const char* key, const std::string& path) {
  if (path.empty()) return;
  if (::access(path.c_str(), R_OK) != 0) r.fail(table, key, path + ": " + text::errno_text(errno));
}

UplinkConfig read(ConfigReader& r) {
  UplinkConfig c;
  c.source = r.name();

  if (!r.has("site", "rig")) r.fail("site", "rig", "is required: the rig's name, as the operations centre knows it");
  if (!r.has("site", "well")) r.fail("site", "well", "is required: the well's name, as the operations centre knows it");
  c.rig = r.string("site", "rig", "");
  if (const std::string why = check_topic_name(c.rig); !why.empty()) r.fail("site", "rig", why);
  c.well = r.string("site", "well", "");
  if (const std::string why = check_topic_name(c.well); !why.empty()) r.fail("site", "well", why);

  c.tls = r.boolean("tls", "enabled", false);
  c.host = r.string("broker", "host", c.host);
  if (!is_host(c.host)) r.fail("broker", "host", "must be a host name or an IPv4 or IPv6 address");
  c.port = static_cast<std::uint16_t>(r.integer("broker", "port", c.tls ? 8883 : 1883, 1, 65535));
  c.client_id = r.string("broker", "client_id", "mwd-uplink-" + c.rig + "-" + c.well);
  if (!is_client_id(c.client_id))
    r.fail("broker", "client_id", "must be 1 to 64 printable ASCII characters, no spaces");
  c.keepalive_s = static_cast<int>(r.integer("broker", "keepalive_s", c.keepalive_s, 5, 3600));
  c.reconnect_min_s = r.number("broker", "reconnect_min_s", c.reconnect_min_s, 0.1, 600.0);
  c.reconnect_max_s = r.number("broker", "reconnect_max_s", c.reconnect_max_s, 0.1, 3600.0);
  if (c.reconnect_max_s < c.reconnect_min_s)
    r.fail("broker", "reconnect_max_s",
           "must not be below reconnect_min_s (" + std::to_string(c.reconnect_min_s) + ")");
  c.max_inflight = static_cast<int>(r.integer("broker", "max_inflight", c.max_inflight, 1, 10000));
  c.ack_timeout_s = r.number("broker", "ack_timeout_s", c.ack_timeout_s, 1.0, 3600.0);

  c.ca_file = r.string("tls", "ca_file", "");
  c.certificate = r.string("tls", "certificate", "");
  c.key = r.string("tls", "key", "");
  if (c.tls && c.ca_file.empty())
    r.fail("tls", "ca_file", "is required with [tls] enabled: the CA that signed the broker's certificate");
  if (!c.tls && (!c.ca_file.empty() || !c.certificate.empty() || !c.key.empty()))
    r.fail("tls", "enabled", "is false, but TLS files are given: set enabled = true, or remove them");
  if (c.certificate.empty() != c.key.empty())
    r.fail("tls", c.certificate.empty() ? "certificate" : "key", "give both certificate and key, or neither");
  // Checked here, so that --check-config (run as the service's user) finds a
  // file the service cannot read before systemd starts it.
  require_readable(r, "tls", "ca_file", c.ca_file);
  require_readable(r, "tls", "certificate", c.certificate);
  require_readable(r, "tls", "key", c.key);

  c.username = r.string("auth", "username", "");
  c.password_file = r.string("auth", "password_file", "");
  if (!c.password_file.empty() && c.username.empty()) r.fail("auth", "password_file", "is given without a username");
  if (!c.username.empty() && !c.tls && !c.loopback_broker())
    r.fail("auth", "username",
           "a password would cross the network in clear text to " + c.host +
               ": enable [tls], or use a broker on this machine (127.0.0.1, ::1, localhost)");

  c.display_socket = r.string("display", "socket", c.display_socket);
  if (c.display_socket.empty() || c.display_socket.size() >= 108)
    r.fail("display", "socket", "must be a path of 1 to 107 bytes");
  c.state_directory = r.string("state", "directory", c.state_directory);
  if (c.state_directory.empty() || c.state_directory.front() != '/')
    r.fail("state", "directory", "must be an absolute path");
  c.live_rate_hz = r.number("live", "rate_hz", c.live_rate_hz, 0.0, 10.0);

  c.log_level = daemon::read_log_level(r);
  r.finish();

  if (!c.username.empty()) {
    std::string path = c.password_file;
    if (path.empty()) path = daemon::credential_path(kPasswordCredential);
    if (path.empty())
      throw ConfigError(c.source +
                        ": [auth] username needs a password: give password_file, or run under systemd "
                        "with LoadCredential=" +
                        std::string(kPasswordCredential) + ":/etc/mwd-uplink/password");
    c.password = daemon::read_private_file(path, "[auth] password file", 1024);
    if (c.password.empty() || c.password.find('\n') != std::string::npos)
      throw ConfigError("[auth] password file " + path + ": the password must be one non-empty line");
  }
  return c;
}

}  // namespace

std::string check_topic_name(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > 64) return "must be at most 64 characters";
  for (const char c : name) {
    if (c == '/' || c == '+' || c == '#')
      return std::string("must not contain '") + c + "': it would change the topic (letters, digits, '.', '_', '-')";
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '-'))
      return "may hold only letters, digits, '.', '_' and '-' (no spaces, '/', '+', '#', '$' or control characters)";
  }
  return "";
}

bool UplinkConfig::loopback_broker() const { return daemon::is_loopback_host(host); }

UplinkConfig load_uplink_config_file(const std::string& path) {
  ConfigReader r = ConfigReader::from_file(path);
  return read(r);
}

UplinkConfig load_uplink_config_string(const std::string& text, const std::string& name) {
  ConfigReader r = ConfigReader::from_string(text, name);
  return read(r);
}

}  // namespace mwd::uplink
