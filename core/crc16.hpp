// CRC-16/MODBUS (reflected polynomial 0xA001, initial value 0xFFFF, no final
// xor; sent low byte first): "123456789" -> 4b37. It closes every Modbus-RTU
// frame, both the tool link's and the PLC slave's.
#pragma once

#include <cstdint>
#include <span>

namespace mwd {

std::uint16_t crc16(std::span<const std::uint8_t> bytes) noexcept;

// One more byte into a running CRC (start from 0xFFFF). A frame followed by
// its own CRC (low byte first) gives 0: the check of an RTU frame.
std::uint16_t crc16_update(std::uint16_t crc, std::uint8_t byte) noexcept;

}  // namespace mwd
