#include "drivers/modbus/rtu_link_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "drivers/modbus/rtu_register_map.hpp"

namespace mwd::drivers::rtu {

namespace {

// The rates termios can set on Linux (libmodbus refuses others).
constexpr std::array<int, 19> kBaudRates{1200,    2400,    4800,    9600,    19200,  38400,  57600,
                                         115200,  230400,  460800,  500000,  576000, 921600, 1000000,
                                         1152000, 1500000, 2000000, 3000000, 4000000};

[[noreturn]] void fail(const std::string& key, const std::string& why) {
  throw std::invalid_argument(key + ": " + why);
}

std::string format_hz(double hz) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", hz);
  return buf;
}

}  // namespace

void RtuLinkConfig::validate() const {
  if (device.empty()) fail("rtu.device", "a serial device is needed (e.g. /dev/ttyUSB0)");
  if (std::find(kBaudRates.begin(), kBaudRates.end(), serial.baud) == kBaudRates.end())
    fail("rtu.baud", std::to_string(serial.baud) + " is not a standard rate (1200 ... 4000000)");
  if (serial.parity != 'N' && serial.parity != 'E' && serial.parity != 'O') fail("rtu.parity", "must be N, E or O");
  if (serial.data_bits != 8) fail("rtu.data_bits", "Modbus-RTU needs 8 data bits");
  if (serial.stop_bits != 1 && serial.stop_bits != 2) fail("rtu.stop_bits", "must be 1 or 2");
  if (slave_id < 1 || slave_id > 247) fail("rtu.slave_id", "must be 1 to 247 (0 is broadcast, which has no reply)");
  if (function != ReadFunction::input_registers && function != ReadFunction::holding_registers)
    fail("rtu.function", "must be 4 (input registers) or 3 (holding registers)");
  if (register_count < kAxisRegisters || register_count > kMapRegisters)
    fail("rtu.register_count", "must be 6 to 9 (axes; + counter; + status; + temperature)");
  if (register_address < 0 || register_address + register_count > 65536)
    fail("rtu.register_address", "must be 0 to " + std::to_string(65536 - register_count));
  if (response_timeout_ms < 1 || response_timeout_ms > 10000) fail("rtu.response_timeout_ms", "must be 1 to 10000");
  if (byte_timeout_ms < 1 || byte_timeout_ms > 1000) fail("rtu.byte_timeout_ms", "must be 1 to 1000");
  if (offline_after_timeouts < 1 || offline_after_timeouts > 1000)
    fail("rtu.offline_after_timeouts", "must be 1 to 1000");
  if (reconnect_min_ms < 1 || reconnect_min_ms > 60000) fail("rtu.reconnect_min_ms", "must be 1 to 60000");
  if (reconnect_max_ms < reconnect_min_ms || reconnect_max_ms > 600000)
    fail("rtu.reconnect_max_ms", "must be from rtu.reconnect_min_ms to 600000");
  if (!std::isfinite(poll_rate_hz) || poll_rate_hz < 0.0)
    fail("rtu.poll_rate_hz", "must be >= 0 (0 = as fast as the tool answers)");
  const double max_hz = max_poll_rate_hz(serial, register_count);
  if (poll_rate_hz > max_hz) {
    char line[32];
    std::snprintf(line, sizeof line, "%d %d%c%d", serial.baud, serial.data_bits, serial.parity, serial.stop_bits);
    fail("rtu.poll_rate_hz", format_hz(poll_rate_hz) + " Hz is faster than " + line + " allows for " +
                                 std::to_string(register_count) + " registers: at most " + format_hz(max_hz) + " Hz (" +
                                 std::to_string(kReadRequestBytes + read_response_bytes(register_count)) +
                                 " bytes of " + std::to_string(bits_per_character(serial)) +
                                 " bits and two inter-frame silences per poll)");
  }
}

std::string RtuLinkConfig::describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "rtu %s %d %d%c%d slave %d fc%02d @%d x%d", device.c_str(), serial.baud,
                serial.data_bits, serial.parity, serial.stop_bits, slave_id, static_cast<int>(function),
                register_address, register_count);
  return buf;
}

}  // namespace mwd::drivers::rtu
