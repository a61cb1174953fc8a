#include "web/web_config.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/host_address.hpp"
#include "daemon/base/log_level_config.hpp"
#include "daemon/base/private_file.hpp"
#include "daemon/base/wellpath_config.hpp"
#include "text/errno_text.hpp"

namespace mwd::web {

namespace {

using daemon::ConfigError;
using daemon::ConfigReader;

constexpr std::size_t kTableRowBytes = 1536;  // a survey record with its wellpath, with room to spare

using daemon::is_host_name;
using daemon::is_ip_literal;

// The token: one line, printable, 16 to 256 characters, in a file readable
// by the service alone (daemon/base/private_file.hpp).
std::string read_token(const std::string& path) {
  std::string text = daemon::read_private_file(path, "[commands] token file", 4096);
  if (text.size() < 16 || text.size() > 256)
    throw ConfigError("[commands] token file " + path + ": the token must be 16 to 256 characters on one line");
  for (const char c : text)
    if (c < 0x21 || c > 0x7e)
      throw ConfigError("[commands] token file " + path +
                        ": the token must be printable ASCII without spaces (e.g. from `openssl rand -hex 24`)");
  return text;
}

WebConfig read(ConfigReader& r) {
  WebConfig c;
  c.source = r.name();
  c.bind = r.string("web", "bind", c.bind);
  if (!is_ip_literal(c.bind))
    r.fail("web", "bind", "must be an IPv4 or IPv6 address (\"127.0.0.1\", \"0.0.0.0\", \"::\")");
  c.port = static_cast<std::uint16_t>(r.integer("web", "port", c.port, 0, 65535));
  if (auto names = r.string_list("web", "host_names")) {
    for (const auto& n : *names)
      if (!is_host_name(n)) r.fail("web", "host_names", "'" + n + "' is not a host name");
    c.host_names = *names;
  }
  c.tls_certificate = r.string("web", "tls_certificate", "");
  c.tls_key = r.string("web", "tls_key", "");
  if (c.tls_certificate.empty() != c.tls_key.empty())
    r.fail("web", c.tls_certificate.empty() ? "tls_key" : "tls_certificate",
           "give both tls_certificate and tls_key, or neither");
  // Checked here, so that --check-config (run as the service's user) finds
  // a file the service cannot read before systemd starts it.
  for (const char* key : {"tls_certificate", "tls_key"}) {
    const std::string& path = std::string_view(key) == "tls_certificate" ? c.tls_certificate : c.tls_key;
    if (!path.empty() && ::access(path.c_str(), R_OK) != 0) r.fail("web", key, path + ": " + text::errno_text(errno));
  }
  c.max_browsers = static_cast<std::size_t>(r.integer("web", "max_browsers", 32, 1, 1000));
  c.max_message_bytes = static_cast<std::size_t>(r.integer("web", "max_message_bytes", 4096, 256, 65536));
  c.browser_buffer_bytes =
      static_cast<std::size_t>(r.integer("web", "browser_buffer_bytes", 1 << 20, 64 * 1024, 64 << 20));
  c.survey_rate_hz = r.number("web", "survey_rate_hz", 10.0, 0.1, 100.0);
  c.write_stall_s = r.number("web", "write_stall_s", 10.0, 1.0, 600.0);

  c.display_socket = r.string("display", "socket", c.display_socket);
  if (c.display_socket.empty() || c.display_socket.size() >= 108)
    r.fail("display", "socket", "must be a path of 1 to 107 bytes");

  c.toolface_history = static_cast<int>(r.integer("page", "toolface_history", 10, 1, 60));
  c.table_rows = static_cast<std::size_t>(r.integer("page", "table_rows", 200, 10, 1000));
  // The table goes to a page whole; a browser's buffer must hold it with
  // room to spare, or every page would be dropped as it connects.
  if (c.browser_buffer_bytes < c.table_rows * kTableRowBytes + 16 * 1024)
    r.fail(r.has("page", "table_rows") ? "page" : "web",
           r.has("page", "table_rows") ? "table_rows" : "browser_buffer_bytes",
           "[page] table_rows = " + std::to_string(c.table_rows) + " needs [web] browser_buffer_bytes of at least " +
               std::to_string(c.table_rows * kTableRowBytes + 16 * 1024) + " (the table goes to a page whole)");

  c.commands_enabled = r.boolean("commands", "enabled", false);
  c.token_file = r.string("commands", "token_file", "");

  // The page's azimuths and the listing share [wellpath] north, as
  // `mwdctl surveys --wellpath` reads it: one setting, not two that can disagree.
  c.wellpath = daemon::read_wellpath_table(r);

  c.log_level = daemon::read_log_level(r);
  r.finish();

  if (c.commands_enabled) {
    std::string path = c.token_file;
    if (path.empty()) {
      const char* dir = std::getenv("CREDENTIALS_DIRECTORY");
      if (!dir || !*dir)
        throw ConfigError(c.source +
                          ": [commands] enabled needs a token: give token_file, or run under systemd with "
                          "LoadCredential=" +
                          std::string(kTokenCredential) + ":/etc/mwd-web/token");
      path = std::string(dir) + "/" + kTokenCredential;
    }
    c.token = read_token(path);
  }
  return c;
}

}  // namespace

bool WebConfig::loopback_bind() const { return bind != "localhost" && daemon::is_loopback_host(bind); }

WebConfig load_web_config_file(const std::string& path) {
  ConfigReader r = ConfigReader::from_file(path);
  return read(r);
}

WebConfig load_web_config_string(const std::string& text, const std::string& name) {
  ConfigReader r = ConfigReader::from_string(text, name);
  return read(r);
}

}  // namespace mwd::web
