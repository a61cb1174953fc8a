// The link's behaviour without a tool: errno classification, a missing
// device (down, retried with backoff, no busy loop), poll()'s time bound.
#include "drivers/modbus/rtu_link.hpp"

#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <time.h>

#include <cerrno>
#include <stdexcept>
#include <vector>

#include "drivers/modbus/rtu_error_class.hpp"

namespace mwd::drivers::rtu {
namespace {

double now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

TEST(RtuErrorClass, EachLibmodbusErrorGoesToItsCounter) {
  EXPECT_EQ(classify_read_errno(ETIMEDOUT), ReadFailure::timeout);
  EXPECT_EQ(classify_read_errno(EMBBADCRC), ReadFailure::crc);
  EXPECT_EQ(classify_read_errno(EMBXILADD), ReadFailure::exception);
  EXPECT_EQ(classify_read_errno(EMBXSBUSY), ReadFailure::exception);
  EXPECT_EQ(classify_read_errno(EMBBADDATA), ReadFailure::bad_reply);
  EXPECT_EQ(classify_read_errno(EMBBADSLAVE), ReadFailure::bad_reply);
  EXPECT_EQ(classify_read_errno(EMBBADEXC), ReadFailure::bad_reply);
  EXPECT_EQ(classify_read_errno(EIO), ReadFailure::link_lost);
  EXPECT_EQ(classify_read_errno(ECONNRESET), ReadFailure::link_lost);
  EXPECT_EQ(classify_read_errno(EBADF), ReadFailure::link_lost);
}

TEST(RtuLink, FactoryRefusesABadConfiguration) {
  RtuLinkConfig c;
  c.device = "/dev/null";
  c.poll_rate_hz = 1000.0;
  EXPECT_THROW(make_rtu_link(c), std::invalid_argument);
}

TEST(RtuLink, AMissingDeviceIsDownAndRetriedWithBackoffWithoutBusyLooping) {
  RtuLinkConfig c;
  c.device = "/nonexistent/ttyUSB-mwd-test";
  c.reconnect_min_ms = 50;
  c.reconnect_max_ms = 200;
  auto link = make_rtu_link(c);
  EXPECT_EQ(link->state(), LinkState::closed);
  std::string error;
  EXPECT_FALSE(link->open(error));
  EXPECT_NE(error.find("/nonexistent/ttyUSB-mwd-test"), std::string::npos) << error;
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_NE(link->last_error().find("ttyUSB-mwd-test"), std::string::npos);

  std::vector<RawFrame> out(4);
  const double start = now_ms();
  int calls = 0;
  int overruns = 0;  // calls past 30 ms + 15 ms; one may be a busy machine's scheduler
  while (now_ms() - start < 600.0) {
    const double t0 = now_ms();
    EXPECT_EQ(link->poll(out, 30), 0u);
    if (now_ms() - t0 > 30.0 + 15.0) ++overruns;
    ++calls;
  }
  // Each call waits out its 30 ms or a retry (no spinning), and never much longer.
  EXPECT_LE(calls, 2 * (600 / 30) + 2);
  EXPECT_LE(overruns, 1);
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_EQ(link->counters().polls, 0u);
  EXPECT_EQ(link->counters().reconnects, 0u);
  link->close();
  EXPECT_EQ(link->state(), LinkState::closed);
  EXPECT_EQ(link->poll(out, 10), 0u);
}

TEST(RtuLink, DescribeNamesTheLine) {
  RtuLinkConfig c;
  c.device = "/dev/ttyS0";
  c.serial = {115200, 'N', 8, 2};
  c.slave_id = 7;
  c.function = ReadFunction::holding_registers;
  EXPECT_EQ(make_rtu_link(c)->describe(), "rtu /dev/ttyS0 115200 8N2 slave 7 fc03 @0 x8");
}

}  // namespace
}  // namespace mwd::drivers::rtu
