#include "daemon/plc/plc_config.hpp"

#include <arpa/inet.h>

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon::plc {

namespace {

bool is_numeric_address(const std::string& s) {
  unsigned char buf[16];
  return ::inet_pton(AF_INET, s.c_str(), buf) == 1 || ::inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

}  // namespace

void read_plc_config(ConfigReader& r, PlcConfig& out) {
  constexpr std::string_view t = "plc";
  out.tcp.enabled = r.boolean(t, "enabled", out.tcp.enabled);
  out.tcp.bind = r.string(t, "bind", out.tcp.bind);
  if (!is_numeric_address(out.tcp.bind))
    r.fail(t, "bind",
           "must be a numeric IPv4 or IPv6 address (e.g. \"127.0.0.1\", \"0.0.0.0\", \"::\"), got \"" + out.tcp.bind +
               "\"");
  out.tcp.port = static_cast<std::uint16_t>(r.integer(t, "port", out.tcp.port, 0, 65535));
  out.tcp.max_clients =
      static_cast<std::size_t>(r.integer(t, "max_clients", static_cast<std::int64_t>(out.tcp.max_clients), 1, 256));
  out.tcp.max_per_source = static_cast<std::size_t>(
      r.integer(t, "max_per_source", static_cast<std::int64_t>(out.tcp.max_per_source), 1, 256));
  if (out.tcp.max_per_source > out.tcp.max_clients)
    r.fail(t, "max_per_source", "must not exceed plc.max_clients (" + std::to_string(out.tcp.max_clients) + ")");
  out.tcp.first_request_timeout_s =
      r.number(t, "first_request_timeout_s", out.tcp.first_request_timeout_s, 0.1, 3600.0);
  out.tcp.request_timeout_s = r.number(t, "request_timeout_s", out.tcp.request_timeout_s, 0.1, 3600.0);
  out.tcp.idle_timeout_s = r.number(t, "idle_timeout_s", out.tcp.idle_timeout_s, 0.1, 86400.0);
  if (const auto allow = r.string_list(t, "allow")) {
    if (allow->empty())
      r.fail(t, "allow", "is empty, which would refuse every PLC; leave the key out to allow any address");
    out.tcp.allow.clear();
    out.tcp.allow_text.clear();
    for (const std::string& a : *allow) {
      std::string why;
      const auto range = parse_range(a, why);
      if (!range) r.fail(t, "allow", why);
      out.tcp.allow.push_back(*range);
      out.tcp.allow_text.push_back(a);
    }
  }
  out.tcp.max_pending_reply_bytes = static_cast<std::size_t>(r.integer(
      t, "max_pending_reply_bytes", static_cast<std::int64_t>(out.tcp.max_pending_reply_bytes), 260, 1 << 20));
  const std::string order = r.string(t, "word_order", out.map.word_order == WordOrder::big ? "big" : "little");
  if (order == "big")
    out.map.word_order = WordOrder::big;
  else if (order == "little")
    out.map.word_order = WordOrder::little;
  else
    r.fail(t, "word_order", "must be \"big\" (high word first, ABCD) or \"little\" (CDAB), got \"" + order + "\"");
  out.map.data_valid_ms = r.integer(t, "data_valid_ms", out.map.data_valid_ms, 1, 600000);

  constexpr std::string_view s = "plc_rtu";
  out.rtu.enabled = r.boolean(s, "enabled", out.rtu.enabled);
  out.rtu.device = r.string(s, "device", out.rtu.device);
  if (out.rtu.enabled && out.rtu.device.empty()) r.fail(s, "device", "is required when plc_rtu.enabled = true");
  if (!out.rtu.device.empty() && out.rtu.device.front() != '/')
    r.fail(s, "device", "must be an absolute path (e.g. /dev/ttyUSB0), got \"" + out.rtu.device + "\"");
  out.rtu.baud = static_cast<int>(r.integer(s, "baud", out.rtu.baud, 1200, 921600));
  const std::string parity = r.string(s, "parity", std::string(1, out.rtu.parity));
  if (parity == "N" || parity == "none")
    out.rtu.parity = 'N';
  else if (parity == "E" || parity == "even")
    out.rtu.parity = 'E';
  else if (parity == "O" || parity == "odd")
    out.rtu.parity = 'O';
  else
    r.fail(s, "parity", "must be \"N\", \"E\" or \"O\" (none, even, odd), got \"" + parity + "\"");
  out.rtu.data_bits = static_cast<int>(r.integer(s, "data_bits", out.rtu.data_bits, 7, 8));
  out.rtu.stop_bits = static_cast<int>(r.integer(s, "stop_bits", out.rtu.stop_bits, 1, 2));
  out.rtu.slave_id = static_cast<int>(r.integer(s, "slave_id", out.rtu.slave_id, 1, 247));
  out.rtu.rs485 = r.boolean(s, "rs485", out.rtu.rs485);
}

}  // namespace mwd::daemon::plc
