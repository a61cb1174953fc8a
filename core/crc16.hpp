// CRC-16/MODBUS (reflected polynomial 0xA001, initial value 0xFFFF, no final
// xor; sent low byte first): "123456789" -> 4b37. It closes every Modbus-RTU
// frame, both the tool link's and the PLC slave's.
#pragma once

#include <cstdint>
#include <span>

namespace mwd {

std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace mwd
