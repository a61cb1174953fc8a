// Line timing against figures worked by hand (11-bit characters for 8E1).
#include "drivers/modbus/rtu_timing.hpp"

#include <gtest/gtest.h>

namespace mwd::drivers::rtu {
namespace {

TEST(RtuTiming, BitsPerCharacterCountStartDataParityStop) {
  EXPECT_EQ(bits_per_character({19200, 'E', 8, 1}), 11);
  EXPECT_EQ(bits_per_character({19200, 'N', 8, 1}), 10);
  EXPECT_EQ(bits_per_character({19200, 'N', 8, 2}), 11);
  EXPECT_EQ(bits_per_character({19200, 'O', 8, 2}), 12);
}

TEST(RtuTiming, SilenceIsThreeAndAHalfCharactersUpTo19200ThenFixed) {
  EXPECT_NEAR(frame_silence_s({19200, 'E', 8, 1}), 3.5 * 11.0 / 19200.0, 1e-12);  // 2.005 ms
  EXPECT_NEAR(frame_silence_s({9600, 'E', 8, 1}), 4.0104167e-3, 1e-9);
  EXPECT_DOUBLE_EQ(frame_silence_s({38400, 'E', 8, 1}), 1.75e-3);
  EXPECT_DOUBLE_EQ(frame_silence_s({115200, 'N', 8, 1}), 1.75e-3);
}

TEST(RtuTiming, FrameSizesOfARegisterRead) {
  EXPECT_EQ(kReadRequestBytes, 8);
  EXPECT_EQ(read_response_bytes(8), 21);
  EXPECT_EQ(read_response_bytes(6), 17);
}

TEST(RtuTiming, At19200Baud8E1EightRegistersTake20_625ms) {
  // 8 + 21 = 29 bytes and 2 x 3.5 characters: 36 characters of 11 bits.
  const SerialFormat f{19200, 'E', 8, 1};
  EXPECT_NEAR(poll_transaction_s(f, 8), 36.0 * 11.0 / 19200.0, 1e-12);
  EXPECT_NEAR(max_poll_rate_hz(f, 8), 48.4848, 1e-3);
}

TEST(RtuTiming, At115200Baud8E1EightRegistersAllowAbout160Hz) {
  // 29 x 95.486 us = 2.7691 ms, plus 2 x 1.75 ms = 6.2691 ms.
  const SerialFormat f{115200, 'E', 8, 1};
  EXPECT_NEAR(poll_transaction_s(f, 8), 6.26910e-3, 1e-8);
  EXPECT_NEAR(max_poll_rate_hz(f, 8), 159.512, 1e-2);
}

// The temperature register: 8 + 23 = 31 bytes, the figures of the wire doc's table.
TEST(RtuTiming, NineRegistersWithTheTemperature) {
  EXPECT_NEAR(poll_transaction_s({19200, 'E', 8, 1}, 9), 38.0 * 11.0 / 19200.0, 1e-12);  // 21.77 ms
  EXPECT_NEAR(max_poll_rate_hz({19200, 'E', 8, 1}, 9), 45.93, 1e-2);
  EXPECT_NEAR(max_poll_rate_hz({115200, 'E', 8, 1}, 9), 154.80, 1e-2);
  EXPECT_NEAR(max_poll_rate_hz({9600, 'E', 8, 1}, 9), 22.97, 1e-2);
}

TEST(RtuTiming, FewerBitsAndFewerRegistersAreFaster) {
  EXPECT_NEAR(max_poll_rate_hz({115200, 'N', 8, 1}, 8), 1.0 / (29.0 * 10.0 / 115200.0 + 3.5e-3), 1e-9);  // 166.2
  EXPECT_NEAR(max_poll_rate_hz({9600, 'E', 8, 1}, 6), 9600.0 / (32.0 * 11.0), 1e-9);                     // 27.27
}

}  // namespace
}  // namespace mwd::drivers::rtu
