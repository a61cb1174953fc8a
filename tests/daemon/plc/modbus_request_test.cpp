#include "daemon/plc/modbus_request.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mwd::daemon::plc {
namespace {

ReadRequest check(std::vector<std::uint8_t> pdu) { return check_request(pdu); }

std::vector<std::uint8_t> read_pdu(std::uint8_t fc, std::uint16_t addr, std::uint16_t qty) {
  return {fc, static_cast<std::uint8_t>(addr >> 8), static_cast<std::uint8_t>(addr),
          static_cast<std::uint8_t>(qty >> 8), static_cast<std::uint8_t>(qty)};
}

TEST(PlcModbusRequest, ReadsOfTheMapAreValid) {
  for (const int fci : {0x03, 0x04}) {
    const auto fc = static_cast<std::uint8_t>(fci);
    EXPECT_EQ(check(read_pdu(fc, 0, 1)).exception, ModbusException::none);
    EXPECT_EQ(check(read_pdu(fc, 0, 125)).exception, ModbusException::none);
    EXPECT_EQ(check(read_pdu(fc, reg::count - 1, 1)).exception, ModbusException::none);
    EXPECT_EQ(check(read_pdu(fc, 9, 125)).exception, ModbusException::none);  // 9..133
  }
}

TEST(PlcModbusRequest, WritesAndUnknownFunctionsAreIllegalFunction) {
  for (const int fc : {0x01, 0x02, 0x05, 0x06, 0x0F, 0x10, 0x16, 0x17, 0x2B, 0x00, 0x7F, 0x83})
    EXPECT_EQ(check({static_cast<std::uint8_t>(fc), 0, 0, 0, 1}).exception, ModbusException::illegal_function) << fc;
  EXPECT_EQ(check({}).exception, ModbusException::illegal_function);
}

TEST(PlcModbusRequest, QuantityAndLength) {
  EXPECT_EQ(check(read_pdu(0x03, 0, 0)).exception, ModbusException::illegal_data_value);
  EXPECT_EQ(check(read_pdu(0x03, 0, 126)).exception, ModbusException::illegal_data_value);
  EXPECT_EQ(check(read_pdu(0x04, 0, 0xFFFF)).exception, ModbusException::illegal_data_value);
  EXPECT_EQ(check({0x03, 0, 0, 0}).exception, ModbusException::illegal_data_value);
  EXPECT_EQ(check({0x03, 0, 0, 0, 1, 0}).exception, ModbusException::illegal_data_value);
}

TEST(PlcModbusRequest, OutsideTheMapIsIllegalAddress) {
  EXPECT_EQ(check(read_pdu(0x03, reg::count, 1)).exception, ModbusException::illegal_data_address);
  EXPECT_EQ(check(read_pdu(0x03, reg::count - 1, 2)).exception, ModbusException::illegal_data_address);
  EXPECT_EQ(check(read_pdu(0x04, 0xFFFF, 125)).exception, ModbusException::illegal_data_address);
  EXPECT_EQ(check(read_pdu(0x03, reg::count - 124, 125)).exception,
            ModbusException::illegal_data_address);  // one past the end
}

TEST(PlcModbusRequest, EncodesRepliesAndExceptions) {
  RegisterImage img{};
  img[10] = 0x2328;
  img[11] = 0xBEEF;
  std::uint8_t out[kMaxPdu];
  bool exc = true;
  int builds = 0;
  const auto pdu = read_pdu(0x04, 10, 2);
  std::size_t n = answer_request(
      pdu,
      [&](RegisterImage& r) {
        r = img;
        ++builds;
      },
      out, exc);
  EXPECT_FALSE(exc);
  EXPECT_EQ(builds, 1);
  ASSERT_EQ(n, 6u);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), (std::vector<std::uint8_t>{0x04, 0x04, 0x23, 0x28, 0xBE, 0xEF}));

  const std::vector<std::uint8_t> write{0x06, 0x00, 0x01, 0x00, 0x03};
  n = answer_request(
      write, [&](RegisterImage&) { ++builds; }, out, exc);
  EXPECT_TRUE(exc);
  EXPECT_EQ(builds, 1);  // no image for a refused request
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), (std::vector<std::uint8_t>{0x86, 0x01}));

  n = answer_request(
      read_pdu(0x03, 200, 1), [&](RegisterImage&) {}, out, exc);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), (std::vector<std::uint8_t>{0x83, 0x02}));
  n = answer_request(
      read_pdu(0x03, 0, 0), [&](RegisterImage&) {}, out, exc);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + n), (std::vector<std::uint8_t>{0x83, 0x03}));

  n = answer_request(
      read_pdu(0x03, 0, 125), [&](RegisterImage&) {}, out, exc);
  EXPECT_EQ(n, 252u);
  EXPECT_EQ(out[1], 250);
}

}  // namespace
}  // namespace mwd::daemon::plc
