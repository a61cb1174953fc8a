#include "drivers/can/error_frame.hpp"

#include <linux/can/error.h>

namespace mwd::drivers::can {

std::uint32_t default_error_mask(bool include_bus_errors) noexcept {
  std::uint32_t m = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT;
  if (include_bus_errors) m |= CAN_ERR_BUSERROR | CAN_ERR_PROT;
  return m;
}

ErrorFrameReport decode_error_frame(std::uint32_t classes, std::span<const std::uint8_t> data) noexcept {
  ErrorFrameReport r;
  r.classes = classes;
  r.bus_off = (classes & CAN_ERR_BUSOFF) != 0;
  r.restarted = (classes & CAN_ERR_RESTARTED) != 0;
  r.bus_error = (classes & (CAN_ERR_BUSERROR | CAN_ERR_PROT)) != 0;
  if ((classes & CAN_ERR_CRTL) != 0 && data.size() > 1) {
    const std::uint8_t c = data[1];
    r.error_passive = (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    r.warning = (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    r.controller_overflow = (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0;
    r.back_to_active = (c & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  constexpr std::uint32_t known = CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_CRTL | CAN_ERR_BUSERROR | CAN_ERR_PROT;
  r.other = (classes & ~known) != 0 || ((classes & CAN_ERR_CRTL) != 0 && !r.error_passive && !r.warning &&
                                        !r.controller_overflow && !r.back_to_active);
  return r;
}

std::string ErrorFrameReport::describe() const {
  std::string s;
  auto add = [&s](const char* what) {
    if (!s.empty()) s += ", ";
    s += what;
  };
  if (bus_off) add("bus-off");
  if (error_passive) add("error-passive");
  if (warning) add("error-warning");
  if (controller_overflow) add("controller overflow");
  if (restarted) add("controller restarted");
  if (back_to_active) add("back to error-active");
  if (bus_error) add("bus error");
  if (other || s.empty()) {
    constexpr char digits[] = "0123456789abcdef";
    std::string hex = "0x";
    for (int shift = 28; shift >= 0; shift -= 4) hex += digits[(classes >> shift) & 0xFu];
    add(("error class " + hex).c_str());
  }
  return s;
}

}  // namespace mwd::drivers::can
