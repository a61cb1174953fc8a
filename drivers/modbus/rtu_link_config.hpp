// Settings of the Modbus-RTU tool link, as the daemon's TOML [rtu] table
// names them. validate() throws std::invalid_argument naming the key
// ("rtu.baud: ..."), so a bad file is refused at start-up, not on the wire.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/modbus/rtu_timing.hpp"

namespace mwd::drivers::rtu {

enum class ReadFunction : std::uint8_t { input_registers = 4, holding_registers = 3 };

struct RtuLinkConfig {
  std::string device;                                     // rtu.device, e.g. /dev/ttyUSB0
  SerialFormat serial{};                                  // rtu.baud, rtu.parity, rtu.data_bits, rtu.stop_bits
  int slave_id = 1;                                       // rtu.slave_id, 1..247
  ReadFunction function = ReadFunction::input_registers;  // rtu.function: 4 (default) or 3
  int register_address = 0;                               // rtu.register_address: where the map starts
  int register_count = 8;          // rtu.register_count: 6..9 (axes, + counter, + status, + temperature)
  double poll_rate_hz = 10.0;      // rtu.poll_rate_hz; 0 = back to back, as fast as the tool answers
  int response_timeout_ms = 100;   // rtu.response_timeout_ms: wait for a reply to start
  int byte_timeout_ms = 20;        // rtu.byte_timeout_ms: longest gap inside a reply
  bool pipeline = true;            // rtu.pipeline: read each reply when the next request goes out (>= 20 Hz)
  bool rs485 = false;              // rtu.rs485: kernel RS-485 mode (TIOCSRS485) after connect
  int offline_after_timeouts = 3;  // rtu.offline_after_timeouts: consecutive timeouts to tool-offline
  int reconnect_min_ms = 100;      // rtu.reconnect_min_ms: first backoff
  int reconnect_max_ms = 2000;     // rtu.reconnect_max_ms: backoff cap (doubles up to it)

  void validate() const;
  std::string describe() const;  // "rtu /dev/ttyUSB0 19200 8E1 slave 1 fc04 @0 x8"
};

}  // namespace mwd::drivers::rtu
