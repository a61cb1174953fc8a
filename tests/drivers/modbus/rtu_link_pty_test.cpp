// The link against a pty whose other end this test holds: a tool that never
// answers (timeouts, tool-offline, poll()'s bound), one that goes away (the
// pty closed: down, then back up through the same name), and one that
// answers, late at times, to pipelined polls.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <poll.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "drivers/modbus/rtu_link.hpp"
#include "drivers/modbus/rtu_register_map.hpp"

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

// A tool on the pty's other end: answers each read request with the
// request's number in the counter register, the third reply `late_ms` late;
// requests after the `last`-th are read and not answered.
class AnsweringTool {
 public:
  AnsweringTool(int fd, int late_ms, int last = 1 << 30)
      : fd_(fd), late_ms_(late_ms), last_(last), thread_([this] { run(); }) {}
  ~AnsweringTool() {
    stop_ = true;
    thread_.join();
  }
  int answered() const { return answered_.load(); }

 private:
  void run() {
    std::vector<std::uint8_t> in;
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      std::array<std::uint8_t, 64> buf{};
      const ssize_t n = ::read(fd_, buf.data(), buf.size());
      if (n <= 0) return;
      in.insert(in.end(), buf.begin(), buf.begin() + n);
      while (in.size() >= 8) {
        in.erase(in.begin(), in.begin() + 8);
        const int k = answered_.load() + 1;
        if (k > last_) continue;
        if (k == 3) std::this_thread::sleep_for(std::chrono::milliseconds(late_ms_));
        ToolRegisters r;
        r.g = {100, 200, 16384};
        r.h = {1000, 2000, 3000};
        r.counter = static_cast<std::uint16_t>(k);
        const auto regs = encode_registers(r);
        std::vector<std::uint8_t> reply{1, 4, 16};
        for (const std::uint16_t v : std::span(regs).first(8)) {  // the link reads 8
          reply.push_back(static_cast<std::uint8_t>(v >> 8));
          reply.push_back(static_cast<std::uint8_t>(v & 0xFF));
        }
        const std::uint16_t crc = crc16(reply);
        reply.push_back(static_cast<std::uint8_t>(crc & 0xFF));
        reply.push_back(static_cast<std::uint8_t>(crc >> 8));
        // Counted before the write: the reader it wakes may look at once.
        answered_ = k;
        if (::write(fd_, reply.data(), reply.size()) != static_cast<ssize_t>(reply.size())) return;
      }
    }
  }
  int fd_;
  int late_ms_;
  int last_;
  std::atomic<bool> stop_{false};
  std::atomic<int> answered_{0};
  std::thread thread_;
};

TEST(RtuLinkPty, PipelinedRepliesAreReadAtTheNextPollAndTheLastAtTheStop) {
  Pty pty;
  RtuLinkConfig c = config_for(pty.slave);
  c.poll_rate_hz = 20.0;  // 50 ms between polls: pipelined (>= 20 Hz)
  c.response_timeout_ms = 15;
  c.byte_timeout_ms = 5;
  auto link = make_rtu_link(c);
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  // The third reply after the response timeout, well before the next poll.
  AnsweringTool tool(pty.master, 28);
  std::vector<RawFrame> out(4);
  std::vector<int> counters;
  std::vector<double> delivery_ms;  // sample to the end of the poll() that returned it
  for (int call = 0; call < 200 && counters.size() < 12; ++call) {
    const std::size_t n = link->poll(out, 100);
    const double now_ns = now_ms() * 1e6;
    for (std::size_t i = 0; i < n; ++i) {
      counters.push_back(out[i].counter);
      delivery_ms.push_back((now_ns - static_cast<double>(out[i].mono_ns)) / 1e6);
    }
  }
  ASSERT_EQ(counters.size(), 12u);
  // Every reply in order, the late third one included: it came after the
  // response timeout but before the next poll, with no other request out.
  for (std::size_t i = 0; i < counters.size(); ++i) EXPECT_EQ(counters[i], static_cast<int>(i + 1)) << i;
  EXPECT_EQ(link->counters().timeouts, 0u);
  EXPECT_EQ(link->state(), LinkState::up);
  // The first poll (link coming up) waits for its reply; after that each
  // frame is handed on at the following poll, about 50 ms after its sample.
  std::sort(delivery_ms.begin() + 1, delivery_ms.end());
  EXPECT_LT(delivery_ms[0], 25.0);
  EXPECT_GT(delivery_ms[6], 30.0) << "replies are not read at the next poll";
  // One request is out: its reply is collected at the stop, not lost.
  EXPECT_EQ(link->counters().polls, 13u);
  EXPECT_EQ(link->finish_in_flight(out, 100), 1u);
  EXPECT_EQ(out[0].counter, 13);
  EXPECT_EQ(link->counters().frames, 13u);
  EXPECT_EQ(link->finish_in_flight(out, 100), 0u) << "nothing is out any more";
  EXPECT_EQ(tool.answered(), 13);
}

TEST(RtuLinkPty, NotPipelinedEachReplyComesWithItsOwnPoll) {
  Pty pty;
  RtuLinkConfig c = config_for(pty.slave);
  c.poll_rate_hz = 25.0;
  c.pipeline = false;
  auto link = make_rtu_link(c);
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  AnsweringTool tool(pty.master, 12);  // within the 40 ms response timeout
  std::vector<RawFrame> out(4);
  int frames = 0;
  for (int call = 0; call < 8; ++call) {
    const std::size_t n = link->poll(out, 100);
    if (n == 1) {
      EXPECT_EQ(out[0].counter, ++frames);
    }
  }
  EXPECT_EQ(frames, 8) << "one frame per poll() call";
  EXPECT_EQ(link->finish_in_flight(out, 100), 0u);
  EXPECT_EQ(tool.answered(), 8);
}

TEST(RtuLinkPty, ALastReplyThatDoesNotComeInTimeIsATimeout) {
  Pty pty;
  RtuLinkConfig c = config_for(pty.slave);
  c.poll_rate_hz = 50.0;
  c.response_timeout_ms = 200;
  auto link = make_rtu_link(c);
  std::string error;
  ASSERT_TRUE(link->open(error)) << error;
  std::vector<RawFrame> out(4);
  AnsweringTool tool(pty.master, 0, 4);  // request 5 goes unanswered
  for (int call = 0; call < 200 && link->counters().frames < 4; ++call) link->poll(out, 100);
  ASSERT_EQ(link->counters().frames, 4u);
  ASSERT_EQ(link->counters().polls, 5u) << "pipelined: request 5 is out when frame 4 is handed on";
  // The stop gives it 5 ms, far less than its 200 ms response timeout.
  EXPECT_EQ(link->finish_in_flight(out, 5), 0u);
  EXPECT_EQ(link->counters().timeouts, 1u) << "an unanswered last request is counted, not forgotten";
  EXPECT_EQ(link->counters().frames, 4u);
}

}  // namespace
}  // namespace mwd::drivers::rtu
