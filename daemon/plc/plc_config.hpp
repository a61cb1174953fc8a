// Configuration of the PLC register server: the [plc] table (Modbus TCP and
// the register map's options) and the [plc_rtu] table (the same map as a
// Modbus-RTU slave on a serial port). docs/plc-registers.md documents both.
#pragma once

#include <cstdint>
#include <string>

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
};

struct PlcTcpConfig {
  bool enabled = true;
  std::string bind = "127.0.0.1";
  std::uint16_t port = 1502;  // 0: any free port (tests)
  std::size_t max_clients = 8;
  double idle_timeout_s = 60.0;           // no complete request for this long: closed
  std::size_t max_pending_reply_bytes = 4096;  // replies the PLC has not read: beyond this, disconnected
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
