#include "drivers/modbus/rtu_register_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string_view>

namespace mwd::drivers::rtu {
namespace {

TEST(RtuRegisterMap, DecodesSignedAxesCounterAndStatus) {
  const std::array<std::uint16_t, 8> regs{0xFFFF, 0x8000, 0x7FFF, 0x0001, 0xC000, 0x0000, 0x1234, 0x0001};
  RawFrame f;
  f.seq = 77;
  f.mono_ns = 5;
  ASSERT_EQ(decode_registers(regs, f), DecodeStatus::ok);
  EXPECT_EQ(f.g, (std::array<std::int16_t, 3>{-1, -32768, 32767}));
  EXPECT_EQ(f.h, (std::array<std::int16_t, 3>{1, -16384, 0}));
  EXPECT_EQ(f.counter, 0x34);  // the low byte of the 16-bit register
  EXPECT_EQ(f.status, kStatusSaturated);
  EXPECT_EQ(f.seq, 77u);  // the link's fields are left alone
  EXPECT_EQ(f.mono_ns, 5);
}

TEST(RtuRegisterMap, ShorterReadsLeaveCounterAndStatusZero) {
  RawFrame f;
  f.counter = 9;
  f.status = 9;
  const std::array<std::uint16_t, 6> axes{1, 2, 3, 4, 5, 6};
  ASSERT_EQ(decode_registers(axes, f), DecodeStatus::ok);
  EXPECT_EQ(f.counter, 0);
  EXPECT_EQ(f.status, 0);
  const std::array<std::uint16_t, 7> with_counter{1, 2, 3, 4, 5, 6, 0x0102};
  ASSERT_EQ(decode_registers(with_counter, f), DecodeStatus::ok);
  EXPECT_EQ(f.counter, 2);
  EXPECT_EQ(f.status, 0);
}

TEST(RtuRegisterMap, RefusesReadsThatDoNotFitTheMap) {
  RawFrame f;
  const std::array<std::uint16_t, 10> ten{};
  EXPECT_EQ(decode_registers(std::span(ten).first(5), f), DecodeStatus::too_few_registers);
  EXPECT_EQ(decode_registers(ten, f), DecodeStatus::too_many_registers);
  EXPECT_NE(std::string_view(to_string(DecodeStatus::too_few_registers)).find("6"), std::string_view::npos);
}

TEST(RtuRegisterMap, EncodeThenDecodeGivesTheSameValues) {
  const ToolRegisters r{{-16384, 0, 16383}, {-200, 20000, -32768}, 65535, 0};
  const auto regs = encode_registers(r);
  EXPECT_EQ(regs[0], 0xC000);
  EXPECT_EQ(regs[5], 0x8000);
  RawFrame f;
  ASSERT_EQ(decode_registers(regs, f), DecodeStatus::ok);
  EXPECT_EQ(f.g, r.g);
  EXPECT_EQ(f.h, r.h);
  EXPECT_EQ(f.counter, 0xFF);
}

// Register 8, read with register_count 9: the tool's temperature, int16 in
// 0.01 degC, 0x8000 for no reading; a read of 8 leaves it unknown.
TEST(RtuRegisterMap, TheNinthRegisterIsTheToolsTemperature) {
  ToolRegisters r;
  r.temperature = -1234;  // -12.34 degC
  const auto regs = encode_registers(r);
  EXPECT_EQ(regs[kTemperatureRegister], 0xFB2E);
  RawFrame f;
  ASSERT_EQ(decode_registers(regs, f), DecodeStatus::ok);
  EXPECT_EQ(f.temperature, -1234);
  ASSERT_EQ(decode_registers(std::span(regs).first(8), f), DecodeStatus::ok);
  EXPECT_EQ(f.temperature, kNoTemperature);
  r.temperature = kNoTemperature;
  ASSERT_EQ(decode_registers(encode_registers(r), f), DecodeStatus::ok);
  EXPECT_EQ(f.temperature, kNoTemperature);
  EXPECT_EQ(encode_registers(r)[kTemperatureRegister], 0x8000);
  EXPECT_EQ(temperature_to_wire(87.456), 8746);
  EXPECT_EQ(temperature_to_wire(-0.004), 0);
  EXPECT_EQ(temperature_to_wire(1e6), 32767);
  EXPECT_EQ(temperature_to_wire(std::nan("")), kNoTemperature);
}

TEST(RtuRegisterMap, Crc16MatchesTheModbusCheckValueAndARealFrame) {
  const std::string_view check = "123456789";
  EXPECT_EQ(crc16({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0x4B37);
  // Read 10 holding registers from 0 at slave 1: on the wire 01 03 00 00 00 0A C5 CD.
  const std::array<std::uint8_t, 6> req{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A};
  EXPECT_EQ(crc16(req), 0xCDC5);
  // A frame followed by its own CRC (low byte first) checks to zero.
  const std::array<std::uint8_t, 8> whole{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A, 0xC5, 0xCD};
  EXPECT_EQ(crc16(whole), 0x0000);
}

}  // namespace
}  // namespace mwd::drivers::rtu
