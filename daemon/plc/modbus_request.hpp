// Answering one Modbus request PDU (function code + data) against the
// read-only register map. Shared by the TCP server and the RTU slave; pure
// and allocation-free, so every request, however malformed, gets a status.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "daemon/plc/register_map.hpp"

namespace mwd::daemon::plc {

inline constexpr std::size_t kMaxPdu = 253;
inline constexpr std::uint16_t kMaxReadQuantity = 125;

enum class ModbusException : std::uint8_t {
  none = 0,
  illegal_function = 0x01,
  illegal_data_address = 0x02,
  illegal_data_value = 0x03,
};

struct ReadRequest {
  ModbusException exception = ModbusException::none;  // none: a valid read of the map
  std::uint8_t function = 0;
  std::uint16_t address = 0;
  std::uint16_t quantity = 0;
};

// FC03/FC04 within the map are valid; writes and unknown functions give 01,
// a length other than 5 or a quantity of 0 or > 125 gives 03, and a block
// reaching past the map gives 02.
ReadRequest check_request(std::span<const std::uint8_t> pdu) noexcept;

// Writes the reply PDU into out (>= kMaxPdu bytes); returns its length.
std::size_t encode_read_reply(const ReadRequest& req, const RegisterImage& image, std::uint8_t* out) noexcept;
std::size_t encode_exception(std::uint8_t function, ModbusException code, std::uint8_t* out) noexcept;

// The whole answer: checks, builds the image only for a valid read (one
// snapshot per request) and encodes. Returns the reply PDU length.
template <class BuildImage>
std::size_t answer_request(std::span<const std::uint8_t> pdu, BuildImage&& build, std::uint8_t* out,
                           bool& was_exception) noexcept {
  const ReadRequest req = check_request(pdu);
  was_exception = req.exception != ModbusException::none;
  if (was_exception) return encode_exception(req.function, req.exception, out);
  RegisterImage image;
  build(image);
  return encode_read_reply(req, image, out);
}

}  // namespace mwd::daemon::plc
