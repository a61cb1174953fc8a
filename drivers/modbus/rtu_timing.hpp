// Modbus-RTU line timing: how long one poll (request, silence, response,
// silence) takes at a given serial setting, and so the fastest poll rate a
// line can carry. Pure arithmetic, no I/O.
#pragma once

#include <cstdint>

namespace mwd::drivers::rtu {

struct SerialFormat {
  int baud = 19200;
  char parity = 'E';  // 'N', 'E' or 'O'
  int data_bits = 8;
  int stop_bits = 1;
};

// Bits on the wire per character: start + data + parity (if any) + stop.
int bits_per_character(const SerialFormat& f) noexcept;
double character_time_s(const SerialFormat& f) noexcept;
// The inter-frame silence: 3.5 character times, but fixed at 1.75 ms above
// 19200 baud (the Modbus serial line specification's rule for fast lines).
double frame_silence_s(const SerialFormat& f) noexcept;

// Bytes of one read request (FC03/FC04: slave, function, address, count, CRC)
// and of its normal response (slave, function, byte count, 2 per register, CRC).
constexpr int kReadRequestBytes = 8;
constexpr int read_response_bytes(int register_count) noexcept { return 5 + 2 * register_count; }

// One complete transaction: request bytes, a silence, response bytes, a
// silence. Turnaround inside the tool is not counted: this is the line's limit.
double poll_transaction_s(const SerialFormat& f, int register_count) noexcept;
double max_poll_rate_hz(const SerialFormat& f, int register_count) noexcept;

}  // namespace mwd::drivers::rtu
