#include "drivers/can/error_frame.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <array>

namespace mwd::drivers::can {
namespace {

TEST(ErrorFrame, DefaultMaskLeavesOutFloodingBusErrors) {
  const std::uint32_t m = default_error_mask(false);
  EXPECT_NE(m & CAN_ERR_BUSOFF, 0u);
  EXPECT_NE(m & CAN_ERR_CRTL, 0u);
  EXPECT_NE(m & CAN_ERR_RESTARTED, 0u);
  EXPECT_EQ(m & CAN_ERR_BUSERROR, 0u);
  EXPECT_NE(default_error_mask(true) & CAN_ERR_BUSERROR, 0u);
}

TEST(ErrorFrame, BusOffAndRestart) {
  const std::array<std::uint8_t, 8> d{};
  const ErrorFrameReport off = decode_error_frame(CAN_ERR_BUSOFF, d);
  EXPECT_TRUE(off.bus_off);
  EXPECT_EQ(off.describe(), "bus-off");
  EXPECT_TRUE(decode_error_frame(CAN_ERR_RESTARTED, d).restarted);
}

TEST(ErrorFrame, ControllerErrorPassiveFromDataByte1) {
  std::array<std::uint8_t, 8> d{};
  d[1] = CAN_ERR_CRTL_RX_PASSIVE;
  const ErrorFrameReport r = decode_error_frame(CAN_ERR_CRTL, d);
  EXPECT_TRUE(r.error_passive);
  EXPECT_FALSE(r.bus_off);
  EXPECT_NE(r.describe().find("error-passive"), std::string::npos);
}

TEST(ErrorFrame, ShortPayloadIsSafe) {
  const ErrorFrameReport r = decode_error_frame(CAN_ERR_CRTL, std::span<const std::uint8_t>{});
  EXPECT_FALSE(r.error_passive);
  EXPECT_TRUE(r.other);
}

}  // namespace
}  // namespace mwd::drivers::can
