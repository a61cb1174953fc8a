// CRC-16/MODBUS against its published check value and a Modbus frame from
// the specification's example, and the property the RTU framers rely on.
#include "core/crc16.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mwd {
namespace {

std::vector<std::uint8_t> bytes_of(std::string_view s) { return {s.begin(), s.end()}; }

TEST(Crc16, CheckValue) {
  EXPECT_EQ(crc16(bytes_of("123456789")), 0x4B37);  // the catalogue's check for CRC-16/MODBUS
  EXPECT_EQ(crc16({}), 0xFFFF) << "the initial value, nothing folded in";
}

// Read holding registers 0..9 of slave 1: 01 03 00 00 00 0A, CRC sent C5 CD.
TEST(Crc16, AModbusRequestFrame) {
  const std::array<std::uint8_t, 6> pdu{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A};
  const std::uint16_t crc = crc16(pdu);
  EXPECT_EQ(crc & 0xFF, 0xC5);  // low byte first on the wire
  EXPECT_EQ(crc >> 8, 0xCD);
}

TEST(Crc16, UpdateByteByByteEqualsTheWhole) {
  const auto data = bytes_of("MWD frame \x01\x02\xff");
  std::uint16_t running = 0xFFFF;
  for (std::uint8_t b : data) running = crc16_update(running, b);
  EXPECT_EQ(running, crc16(data));
}

TEST(Crc16, AFrameFollowedByItsCrcChecksToZeroAndAnyFlippedBitIsSeen) {
  std::vector<std::uint8_t> frame{0x11, 0x10, 0x00, 0x01, 0x00, 0x02, 0x04, 0x00, 0x0A, 0x01, 0x02};
  const std::uint16_t crc = crc16(frame);
  frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  EXPECT_EQ(crc16(frame), 0);
  for (std::size_t i = 0; i < frame.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> bad = frame;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
      EXPECT_NE(crc16(bad), 0) << "byte " << i << " bit " << bit;
    }
}

}  // namespace
}  // namespace mwd
