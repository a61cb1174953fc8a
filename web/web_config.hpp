// mwd-web's configuration (/etc/mwd-web/mwd-web.toml): read and validated
// like mwdd's (daemon/base/config_reader.hpp): every value typed and ranged,
// unknown tables and keys refused, errors naming the file, line and key.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <vector>
#include "daemon/base/log.hpp"

#include "survey_log/survey_listing.hpp"

namespace mwd::web {

inline constexpr const char* kDefaultConfigPath = "/etc/mwd-web/mwd-web.toml";
inline constexpr const char* kTokenCredential = "mwd-web-token";  // LoadCredential= name

struct WebConfig {
  std::string source;  // the file, for messages

  // [web]
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8080;            // 0: any free port (tests; the port is logged)
  std::vector<std::string> host_names;  // names besides IP literals and localhost that Host may carry
  std::string tls_certificate;          // PEM; with tls_key, the page is served over HTTPS
  std::string tls_key;
  std::size_t max_browsers = 32;
  std::size_t max_message_bytes = 4096;         // a larger WebSocket message closes that connection
  std::size_t browser_buffer_bytes = 1u << 20;  // a browser with more unsent is dropped
  double survey_rate_hz = 10.0;                 // SURVEY lines to each browser, at most
  double write_stall_s = 10.0;                  // a browser whose write waits this long is dropped

  // [display]: the mwdd display socket
  std::string display_socket = "/run/mwdd/display.sock";

  // [page] (the page's north is [wellpath] north)
  int toolface_history = 10;
  std::size_t table_rows = 200;  // surveys sent to a page (the CSV has them all)

  // [commands]
  bool commands_enabled = false;
  std::string token_file;  // "" : $CREDENTIALS_DIRECTORY/mwd-web-token
  std::string token;       // read at start-up; never logged or sent

  // [wellpath]
  survey_log::WellpathSettings wellpath;

  // [log]
  daemon::log::Level log_level = daemon::log::Level::info;

  bool loopback_bind() const;
  bool tls() const { return !tls_certificate.empty(); }
};

// Throws daemon::ConfigError. Reads the token file when commands are on.
WebConfig load_web_config_file(const std::string& path);
WebConfig load_web_config_string(const std::string& text, const std::string& name);

}  // namespace mwd::web
