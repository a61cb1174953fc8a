#include "daemon/plc/modbus_request.hpp"

namespace mwd::daemon::plc {

ReadRequest check_request(std::span<const std::uint8_t> pdu) noexcept {
  ReadRequest r;
  if (pdu.empty()) {
    r.exception = ModbusException::illegal_function;
    return r;
  }
  r.function = pdu[0];
  if (r.function != 0x03 && r.function != 0x04) {  // writes (05 06 0F 10 16 17) and all others
    r.exception = ModbusException::illegal_function;
    return r;
  }
  if (pdu.size() != 5) {
    r.exception = ModbusException::illegal_data_value;
    return r;
  }
  r.address = static_cast<std::uint16_t>(pdu[1] << 8 | pdu[2]);
  r.quantity = static_cast<std::uint16_t>(pdu[3] << 8 | pdu[4]);
  if (r.quantity == 0 || r.quantity > kMaxReadQuantity)
    r.exception = ModbusException::illegal_data_value;
  else if (static_cast<std::uint32_t>(r.address) + r.quantity > reg::count)
    r.exception = ModbusException::illegal_data_address;
  return r;
}

std::size_t encode_read_reply(const ReadRequest& req, const RegisterImage& image, std::uint8_t* out) noexcept {
  out[0] = req.function;
  out[1] = static_cast<std::uint8_t>(req.quantity * 2);
  for (std::size_t i = 0; i < req.quantity; ++i) {
    const std::uint16_t v = image[req.address + i];
    out[2 + 2 * i] = static_cast<std::uint8_t>(v >> 8);
    out[3 + 2 * i] = static_cast<std::uint8_t>(v & 0xFF);
  }
  return 2 + 2 * static_cast<std::size_t>(req.quantity);
}

std::size_t encode_exception(std::uint8_t function, ModbusException code, std::uint8_t* out) noexcept {
  out[0] = static_cast<std::uint8_t>(function | 0x80);
  out[1] = static_cast<std::uint8_t>(code);
  return 2;
}

}  // namespace mwd::daemon::plc
