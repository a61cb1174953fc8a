// Configuration of the PLC register server: the [plc] table (Modbus TCP and
// the register map's options) and the [plc_rtu] table (the same map as a
// Modbus-RTU slave on a serial port). docs/plc-registers.md documents both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/plc/peer_policy.hpp"

namespace mwd::daemon {
class ConfigReader;
}

namespace mwd::daemon::plc {

// Order of the two registers of a 32-bit value: big = high word first (ABCD),
// little = low word first (CDAB). Bytes within a register are always big-endian.
enum class WordOrder { big, little };

struct PlcMapConfig {
  WordOrder word_order = WordOrder::big;
  std::int64_t data_valid_ms = 1000;  // a frame older than this clears "data valid"
  bool replay = false;                // mwdd plays a recording ([link] kind = "replay"): status bit 12
};

struct PlcTcpConfig {
  bool enabled = true;
  std::string bind = "127.0.0.1";
  std::uint16_t port = 1502;             // 0: any free port (tests)
  std::size_t max_clients = 16;          // when all are taken, a new connection evicts one (peer_policy.hpp)
  std::size_t max_per_source = 2;        // connections from one address; a further one replaces its oldest
  double first_request_timeout_s = 5.0;  // no complete request this long after connecting: closed
  double request_timeout_s = 2.0;        // a request begun and not complete this long after its first byte: closed
  double idle_timeout_s = 60.0;          // no request for this long after the last one: closed
  std::size_t max_pending_reply_bytes = 4096;  // replies the PLC has not read: beyond this, disconnected
  std::vector<AddressRange> allow;             // empty: any address; else only these (at accept)
  std::vector<std::string> allow_text;         // as written, for the start-up line
};

struct PlcRtuConfig {
  bool enabled = false;
  std::string device;  // e.g. /dev/ttyUSB0
  int baud = 19200;
  char parity = 'E';  // 'N', 'E', 'O'
  int data_bits = 8;
  int stop_bits = 1;
  int slave_id = 1;
  bool rs485 = false;  // kernel RS-485 mode (TIOCSRS485), for adapters that need it
};

struct PlcConfig {
  PlcMapConfig map;
  PlcTcpConfig tcp;
  PlcRtuConfig rtu;
};

// Reads [plc] and [plc_rtu]; throws ConfigError naming file, line, key and reason.
void read_plc_config(ConfigReader& r, PlcConfig& out);

}  // namespace mwd::daemon::plc
