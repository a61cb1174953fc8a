#include "drivers/modbus/rtu_link_config.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

namespace mwd::drivers::rtu {
namespace {

RtuLinkConfig good() {
  RtuLinkConfig c;
  c.device = "/dev/ttyUSB0";
  return c;
}

// The message of the exception validate() throws, or "" when it does not.
std::string refusal(const std::function<void(RtuLinkConfig&)>& change) {
  RtuLinkConfig c = good();
  change(c);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RtuLinkConfig, DefaultsWithADeviceAreValid) {
  EXPECT_NO_THROW(good().validate());
  EXPECT_EQ(good().describe(), "rtu /dev/ttyUSB0 19200 8E1 slave 1 fc04 @0 x8");
}

TEST(RtuLinkConfig, EachBadSettingIsRefusedNamingItsKey) {
  EXPECT_EQ(refusal([](auto& c) { c.device.clear(); }).rfind("rtu.device:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.serial.baud = 12345; }).rfind("rtu.baud:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.serial.parity = 'X'; }).rfind("rtu.parity:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.serial.data_bits = 7; }).rfind("rtu.data_bits:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.serial.stop_bits = 3; }).rfind("rtu.stop_bits:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.slave_id = 0; }).rfind("rtu.slave_id:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.slave_id = 248; }).rfind("rtu.slave_id:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.function = static_cast<ReadFunction>(6); }).rfind("rtu.function:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.register_count = 5; }).rfind("rtu.register_count:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.register_count = 10; }).rfind("rtu.register_count:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.register_address = 65530; }).rfind("rtu.register_address:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.response_timeout_ms = 0; }).rfind("rtu.response_timeout_ms:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.byte_timeout_ms = 0; }).rfind("rtu.byte_timeout_ms:", 0), 0u);
  EXPECT_EQ(refusal([](auto& c) { c.reconnect_max_ms = c.reconnect_min_ms - 1; }).rfind("rtu.reconnect_max_ms:", 0),
            0u);
  EXPECT_EQ(refusal([](auto& c) { c.poll_rate_hz = -1.0; }).rfind("rtu.poll_rate_hz:", 0), 0u);
}

TEST(RtuLinkConfig, ARateTheLineCannotCarryIsRefusedWithItsMaximum) {
  // 19200 8E1, 8 registers: at most 48.5 polls/s.
  EXPECT_EQ(refusal([](auto& c) { c.poll_rate_hz = 48.0; }), "");
  const std::string e = refusal([](auto& c) { c.poll_rate_hz = 49.0; });
  EXPECT_EQ(e.rfind("rtu.poll_rate_hz: 49.0 Hz", 0), 0u) << e;
  EXPECT_NE(e.find("19200 8E1"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 48.5 Hz"), std::string::npos) << e;
  // 115200: 159.5; 160 is too fast, 159 is fine.
  EXPECT_EQ(refusal([](auto& c) {
              c.serial.baud = 115200;
              c.poll_rate_hz = 159.0;
            }),
            "");
  const std::string e2 = refusal([](auto& c) {
    c.serial.baud = 115200;
    c.poll_rate_hz = 160.0;
  });
  EXPECT_NE(e2.find("at most 159.5 Hz"), std::string::npos) << e2;
  // Free-running (0) is always allowed: the line paces itself.
  EXPECT_EQ(refusal([](auto& c) {
              c.serial.baud = 1200;
              c.poll_rate_hz = 0.0;
            }),
            "");
}

}  // namespace
}  // namespace mwd::drivers::rtu
