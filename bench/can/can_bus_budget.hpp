// Bit budget of one sample on classic CAN: SYNC (0 bytes) plus TPDO1 and
// TPDO2 (7 bytes each, 8 with the temperature channel), 11-bit identifiers,
// with worst-case bit stuffing.
#pragma once

namespace mwd::bench {

// Bits of one classic base-format data frame with n data bytes, including
// the 3-bit interframe space, with the worst-case number of stuff bits.
// Unstuffed: SOF 1, id 11, RTR 1, IDE 1, r0 1, DLC 4, data 8n, CRC 15,
// CRC delim 1, ACK 2, EOF 7, IFS 3 = 47 + 8n. Stuffing covers SOF through
// the CRC (34 + 8n bits): at most one stuff bit per 4 after the first 5.
constexpr int classic_frame_bits_worst(int n) { return 47 + 8 * n + (34 + 8 * n - 1) / 4; }

constexpr int sample_bits_worst(int tpdo_bytes = 7) {
  return classic_frame_bits_worst(0) + 2 * classic_frame_bits_worst(tpdo_bytes);
}

constexpr double max_samples_per_s(double bitrate, int tpdo_bytes = 7) {
  return bitrate / sample_bits_worst(tpdo_bytes);
}

static_assert(classic_frame_bits_worst(8) == 135, "the textbook worst case for 8 bytes");
static_assert(sample_bits_worst() == 305);
static_assert(sample_bits_worst(8) == 325);

}  // namespace mwd::bench
