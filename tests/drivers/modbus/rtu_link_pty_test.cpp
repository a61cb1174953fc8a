// The link against a pty whose other end this test holds: a tool that never
// answers (timeouts, tool-offline, poll()'s bound), and one that goes away
// (the pty closed: down, then back up through the same name).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/modbus/rtu_link.hpp"

namespace mwd::drivers::rtu {
namespace {

double now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    std::array<char, 128> name{};
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0 || ptsname_r(master, name.data(), name.size()) != 0)
      ADD_FAILURE() << "no pty";
    slave = name.data();
  }
  ~Pty() { close_master(); }
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
};

RtuLinkConfig config_for(const std::string& device) {
  RtuLinkConfig c;
  c.device = device;
  c.serial.baud = 115200;
  c.poll_rate_hz = 0.0;
  c.response_timeout_ms = 40;
  c.byte_timeout_ms = 5;
  c.offline_after_timeouts = 3;
  c.reconnect_min_ms = 20;
  c.reconnect_max_ms = 80;
  return c;
}

TEST(RtuLinkPty, ASilentToolTimesOutGoesOfflineAndPollStaysWithinItsBound) {
  Pty pty;
  auto link = make_rtu_link(config_for(pty.slave));
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  EXPECT_EQ(link->state(), LinkState::connecting);
  std::vector<RawFrame> out(1);
  // Durations of poll() calls; the checks take the majority, so that one call
  // descheduled on a busy machine does not decide the outcome.
  auto within = [&](int max_wait_ms, double bound_ms, int calls) {
    int ok = 0;
    for (int i = 0; i < calls; ++i) {
      const double t0 = now_ms();
      EXPECT_EQ(link->poll(out, max_wait_ms), 0u);
      if (now_ms() - t0 <= bound_ms) ++ok;
    }
    return ok;
  };
  // The response timeout (40 ms), not the caller's 100 ms, bounds each call.
  EXPECT_GE(within(100, 40.0 + 15.0, 3), 2);
  EXPECT_EQ(link->counters().timeouts, 3u);
  EXPECT_EQ(link->state(), LinkState::tool_offline);
  EXPECT_NE(link->last_error().find("no reply from slave 1"), std::string::npos) << link->last_error();
  // A short max_wait cuts the wait down, and poll() keeps to it (offline: the
  // backoff probe or the cut response timeout).
  EXPECT_GE(within(10, 10.0 + 8.0, 5), 4);
  // The request really went out on the line: 8 bytes, FC04, address 0, 8 registers.
  std::array<std::uint8_t, 64> seen{};
  const ssize_t n = ::read(pty.master, seen.data(), seen.size());
  ASSERT_GE(n, 8);
  EXPECT_EQ(seen[0], 1);
  EXPECT_EQ(seen[1], 4);
  EXPECT_EQ(seen[5], 8);
}

TEST(RtuLinkPty, APortThatVanishesIsDownAndReopenedWithBackoff) {
  Pty pty;
  // Through a link of our own, as udev's by-id names: once the pty is gone its
  // /dev/pts number may be reused by another process's pty, the link not.
  const std::string name = "/tmp/mwd-rtu-pty-test-" + std::to_string(getpid());
  ::unlink(name.c_str());
  ASSERT_EQ(::symlink(pty.slave.c_str(), name.c_str()), 0);
  auto link = make_rtu_link(config_for(name));
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  pty.close_master();  // the adapter is pulled: reads and writes now fail
  ::unlink(name.c_str());
  std::vector<RawFrame> out(1);
  for (int i = 0; i < 5 && link->state() != LinkState::down; ++i) link->poll(out, 50);
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_NE(link->last_error().find("device lost"), std::string::npos) << link->last_error();
  // Retries go on with backoff, each call bounded.
  const double start = now_ms();
  int calls = 0;
  while (now_ms() - start < 300.0) {
    link->poll(out, 25);
    ++calls;
  }
  // A call whose retry falls due returns after that attempt, so a few calls
  // end early; a busy loop would make thousands.
  EXPECT_LE(calls, 2 * (300 / 25) + 2);
  EXPECT_EQ(link->state(), LinkState::down);
  EXPECT_NE(link->last_error().find("No such file"), std::string::npos) << link->last_error();
}

}  // namespace
}  // namespace mwd::drivers::rtu
