// The one narrow interface between mwdd and a downhole tool: open, poll,
// frames out with their receive time, close, health counters. A link owns
// its own timing (SYNC rate on CAN, request rate on Modbus) and its own
// recovery (reconnect with backoff); the caller only polls and reads state.
// No exceptions leave poll(): failures are counted and reflected in state().
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

namespace mwd::drivers {

// The tool's temperature as the links carry it: int16 in 0.01 degC, with
// 0x8000 meaning no reading (also what a link without the channel gives).
inline constexpr std::int16_t kNoTemperature = INT16_MIN;
// degC to the wire (rounded, clamped to what int16 carries); NaN: none.
constexpr std::int16_t temperature_to_wire(double c) noexcept {
  if (!(c == c)) return kNoTemperature;
  const double x = c * 100.0 + (c >= 0 ? 0.5 : -0.5);
  return x >= 32767.0 ? std::int16_t{32767} : x <= -32767.0 ? std::int16_t{-32767} : static_cast<std::int16_t>(x);
}

// One complete six-axis sample in raw sensor counts, sensor axes (the
// daemon applies calibration and the axis map).
struct RawFrame {
  // The sample's time: when it was received, or, on a polled link, when
  // the request reached the tool (which samples on it).
  std::int64_t mono_ns = 0;                   // CLOCK_MONOTONIC
  std::int64_t utc_ns = 0;                    // CLOCK_REALTIME
  std::uint64_t seq = 0;                      // assigned by the link, increments per frame delivered
  std::array<std::int16_t, 3> g{};            // Gx, Gy, Gz counts
  std::array<std::int16_t, 3> h{};            // Hx, Hy, Hz counts
  std::uint8_t counter = 0;                   // the tool's own sample counter
  std::uint16_t status = 0;                   // the tool's status word, where the link carries one
  std::int16_t temperature = kNoTemperature;  // 0.01 degC, where the link carries it
};

enum class LinkState : std::uint8_t {
  closed,        // not opened, or closed
  connecting,    // opening, or waiting for the tool to start
  up,            // frames arriving
  tool_offline,  // interface fine, but the tool is silent (heartbeat or response timeouts)
  down,          // interface or device gone; retrying with backoff
};
const char* to_string(LinkState s) noexcept;

// Monotonic counters; a reader takes a copy.
struct LinkCounters {
  std::uint64_t frames = 0;            // complete frames delivered
  std::uint64_t polls = 0;             // SYNCs sent / requests made
  std::uint64_t timeouts = 0;          // response or pairing timeouts
  std::uint64_t crc_errors = 0;        // Modbus CRC failures
  std::uint64_t exceptions = 0;        // Modbus exception responses
  std::uint64_t bus_errors = 0;        // CAN error frames (bus-off, error-passive, ...)
  std::uint64_t kernel_drops = 0;      // SO_RXQ_OVFL
  std::uint64_t unpaired_dropped = 0;  // a TPDO half whose partner never came
  std::uint64_t bad_frames = 0;        // wrong length, unknown id, malformed reply
  std::uint64_t tx_retries = 0;        // ENOBUFS and similar, retried
  std::uint64_t tx_errors = 0;         // sends given up
  std::uint64_t reconnects = 0;        // times the link was re-established
  std::uint64_t heartbeats = 0;        // CAN heartbeats seen
};

class ToolLink {
 public:
  virtual ~ToolLink() = default;

  // Start-up: opens the interface or device. On failure returns false and
  // sets error (the daemon then reports and, for a missing device, keeps
  // retrying through poll()).
  virtual bool open(std::string& error) = 0;

  // Does at most one poll period of work (send the poll, wait for and decode
  // what arrives, or sleep a bounded backoff while down) and writes the
  // complete frames into out, returning how many. Never blocks longer than
  // max_wait_ms. noexcept: every failure is a counter and a state.
  virtual std::size_t poll(std::span<RawFrame> out, int max_wait_ms) noexcept = 0;

  // At a stop, before close(): waits (at most max_wait_ms) for what is
  // still on its way, such as the reply to a pipelined request, and writes
  // it into out, so that the last sample is not lost (what does not come in
  // time is counted as a timeout). Starts nothing new.
  virtual std::size_t finish_in_flight(std::span<RawFrame> /*out*/, int /*max_wait_ms*/) noexcept { return 0; }

  virtual void close() noexcept = 0;

  virtual LinkState state() const noexcept = 0;
  virtual LinkCounters counters() const noexcept = 0;
  // A short human-readable description, e.g. "can vcan0 node 5".
  virtual std::string describe() const = 0;
  // The last error text (empty when none), for status displays and logs.
  virtual std::string last_error() const = 0;
};

}  // namespace mwd::drivers
