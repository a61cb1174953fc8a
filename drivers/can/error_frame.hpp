// Decoding of SocketCAN error frames (CAN_ERR_FLAG set) into what the link
// reports: bus-off, error-passive, warning, controller restarted, overflows.
// Pure code; the class bits are those of <linux/can/error.h>.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace mwd::drivers::can {

// The error classes the link subscribes to by default; bus errors (0x80)
// are added only on request because a faulty bus raises one per frame.
std::uint32_t default_error_mask(bool include_bus_errors) noexcept;

struct ErrorFrameReport {
  bool bus_off = false;
  bool error_passive = false;   // rx or tx error-passive
  bool warning = false;         // rx or tx error warning level
  bool restarted = false;       // controller restarted (after bus-off)
  bool back_to_active = false;  // controller back to error-active
  bool controller_overflow = false;
  bool bus_error = false;     // protocol violation / bus error class
  bool other = false;         // any other class bit
  std::uint32_t classes = 0;  // the class bits as received

  // e.g. "bus-off", "error-passive (rx)", "controller restarted"
  std::string describe() const;
};

// classes: the frame's can_id without CAN_ERR_FLAG; data: its payload (0..8 bytes).
ErrorFrameReport decode_error_frame(std::uint32_t classes, std::span<const std::uint8_t> data) noexcept;

}  // namespace mwd::drivers::can
