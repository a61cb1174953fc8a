// The link without any CAN interface: it must fail to open with a clear
// error, report "down", retry with a bounded sleep per poll, and never crash.
// Runs on any machine (the interface name does not exist).
#include "drivers/can/can_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace mwd::drivers::can {
namespace {

CanLinkConfig missing_interface() {
  CanLinkConfig c;
  c.interface = "mwdnocan9";
  return c;
}

TEST(SocketCanLinkOffline, ConstructorValidates) {
  CanLinkConfig c = missing_interface();
  c.node_id = 200;
  EXPECT_THROW(SocketCanLink{c}, std::invalid_argument);
  EXPECT_THROW(make_can_link(c), std::invalid_argument);
}

TEST(SocketCanLinkOffline, OpenFailsWithReasonAndLinkIsDown) {
  auto link = make_can_link(missing_interface());
  EXPECT_EQ(link->state(), LinkState::closed);
  EXPECT_EQ(link->describe(), "can mwdnocan9 node 5");
  std::string error;
  EXPECT_FALSE(link->open(error));
  EXPECT_NE(error.find("mwdnocan9"), std::string::npos) << error;
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_FALSE(link->last_error().empty());
}

TEST(SocketCanLinkOffline, PollWhileDownSleepsBoundedAndReturnsNothing) {
  auto link = make_can_link(missing_interface());
  std::string error;
  link->open(error);
  std::vector<RawFrame> out(8);
  const auto t0 = std::chrono::steady_clock::now();
  int calls = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(300)) {
    EXPECT_EQ(link->poll(out, 20), 0u);
    ++calls;
  }
  // Each call sleeps towards the next retry (never busy-loops), but no longer than max_wait_ms.
  EXPECT_LE(calls, 40);
  EXPECT_GE(calls, 5);
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_EQ(link->counters().polls, 0u);
  EXPECT_EQ(link->counters().reconnects, 0u);
  const auto t1 = std::chrono::steady_clock::now();
  link->poll(out, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::milliseconds(15));
  link->close();
  EXPECT_EQ(link->state(), LinkState::closed);
  EXPECT_EQ(link->poll(out, 10), 0u);
}

}  // namespace
}  // namespace mwd::drivers::can
