// A CAN frame as the wire code sees it: identifier, length, payload. Kept
// free of <linux/can.h> so the codec, the pairing and the fuzzer are pure
// code; the socket layer converts to and from struct can(fd)_frame.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace mwd::drivers::can {

struct CanFrame {
  std::uint32_t id = 0;   // 11-bit (or 29-bit when extended) identifier, no flag bits
  std::uint8_t len = 0;   // payload bytes: 0..8 classic, up to 64 FD
  bool extended = false;  // 29-bit identifier
  bool remote = false;    // RTR
  bool fd = false;        // a CAN FD frame
  std::array<std::uint8_t, 64> data{};

  std::span<const std::uint8_t> payload() const noexcept { return {data.data(), len}; }
};

}  // namespace mwd::drivers::can
