#include "drivers/modbus/rtu_timing.hpp"

namespace mwd::drivers::rtu {

int bits_per_character(const SerialFormat& f) noexcept {
  return 1 + f.data_bits + (f.parity == 'N' ? 0 : 1) + f.stop_bits;
}

double character_time_s(const SerialFormat& f) noexcept {
  return static_cast<double>(bits_per_character(f)) / static_cast<double>(f.baud);
}

double frame_silence_s(const SerialFormat& f) noexcept { return f.baud > 19200 ? 1.75e-3 : 3.5 * character_time_s(f); }

double poll_transaction_s(const SerialFormat& f, int register_count) noexcept {
  const int bytes = kReadRequestBytes + read_response_bytes(register_count);
  return static_cast<double>(bytes) * character_time_s(f) + 2.0 * frame_silence_s(f);
}

double max_poll_rate_hz(const SerialFormat& f, int register_count) noexcept {
  return 1.0 / poll_transaction_s(f, register_count);
}

}  // namespace mwd::drivers::rtu
