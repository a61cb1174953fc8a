#include "drivers/can/can_config.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace mwd::drivers::can {
namespace {

std::string message_of(const CanLinkConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CanLinkConfig, DefaultsAreValid) {
  CanLinkConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.tpdo1(), 0x185u);
  EXPECT_EQ(c.tpdo2(), 0x285u);
  EXPECT_EQ(c.heartbeat(), 0x705u);
  EXPECT_EQ(c.emcy(), 0x085u);
}

TEST(CanLinkConfig, ErrorsNameTheTomlKey) {
  CanLinkConfig c;
  c.node_id = 0;
  EXPECT_NE(message_of(c).find("can.node_id"), std::string::npos);
  c = {};
  c.interface = "";
  EXPECT_NE(message_of(c).find("can.interface"), std::string::npos);
  c = {};
  c.interface = "a-name-that-is-too-long";
  EXPECT_NE(message_of(c).find("can.interface"), std::string::npos);
  c = {};
  c.tpdo1_id = 0x800;
  EXPECT_NE(message_of(c).find("can.tpdo1_id"), std::string::npos);
  c = {};
  c.poll_rate_hz = 0.0;
  EXPECT_NE(message_of(c).find("can.poll_rate_hz"), std::string::npos);
  c = {};
  c.pair_timeout_ms = 0;
  EXPECT_NE(message_of(c).find("can.pair_timeout_ms"), std::string::npos);
  c = {};
  c.heartbeat_timeout_ms = 1;
  EXPECT_NE(message_of(c).find("can.heartbeat_timeout_ms"), std::string::npos);
  c = {};
  c.g_scale = 0.0;
  EXPECT_NE(message_of(c).find("can.g_scale"), std::string::npos);
}

TEST(CanLinkConfig, CollidingIdentifiersAreRefused) {
  CanLinkConfig c;
  c.tpdo2_id = c.tpdo1();
  const std::string m = message_of(c);
  EXPECT_NE(m.find("can.tpdo2_id"), std::string::npos) << m;
  EXPECT_NE(m.find("can.tpdo1_id"), std::string::npos) << m;
  c = {};
  c.emcy_id = c.sync_id;
  EXPECT_NE(message_of(c).find("can.emcy_id"), std::string::npos);
}

}  // namespace
}  // namespace mwd::drivers::can
