// A raw SocketCAN socket (AF_CAN, CAN_RAW) bound to one interface: receive
// filters, error frames, kernel drop counts (SO_RXQ_OVFL), kernel receive
// timestamps (SO_TIMESTAMP), optional CAN FD, and writes with a bounded
// retry on ENOBUFS. Used by the link and by mwd-sim. Every call returns a
// status; nothing throws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/can/can_frame.hpp"

namespace mwd::drivers::can {

enum class IoStatus : std::uint8_t {
  ok,
  would_block,  // nothing to read / no frame within the wait
  down,         // interface down or gone (ENETDOWN, ENODEV, ENXIO): reopen
  error,        // anything else (text in last_error())
};
const char* to_string(IoStatus s) noexcept;

struct CanSocketOptions {
  std::vector<std::uint32_t> receive_ids;  // standard identifiers admitted by CAN_RAW_FILTER
  std::uint32_t error_mask = 0;            // CAN_RAW_ERR_FILTER classes (0: no error frames)
  bool fd = false;                         // CAN_RAW_FD_FRAMES; needs the interface's MTU to be CANFD_MTU
};

struct ReceivedFrame {
  CanFrame frame;
  bool is_error = false;           // an error frame: frame.id holds the class bits
  std::int64_t mono_ns = 0;        // kernel receive time moved onto CLOCK_MONOTONIC
  std::int64_t utc_ns = 0;         // kernel receive time (SO_TIMESTAMP), CLOCK_REALTIME
  std::uint32_t kernel_drops = 0;  // SO_RXQ_OVFL running total for this socket
  bool has_drop_count = false;
};

struct TxStats {
  std::uint64_t retries = 0;  // ENOBUFS/EAGAIN waits
  std::uint64_t errors = 0;   // frames given up
};

// Interface facts from the kernel, for open and for reconnect checks.
struct InterfaceInfo {
  unsigned index = 0;   // 0: no such interface
  bool up = false;      // IFF_UP
  int mtu = 0;          // 16 classic, 72 CAN FD
  bool is_can = false;  // ARPHRD_CAN (vcan, a CAN controller), not e.g. Ethernet
};
InterfaceInfo query_interface(const std::string& name) noexcept;

class CanSocket {
 public:
  CanSocket() = default;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  ~CanSocket() { close(); }

  // Creates, configures and binds. On failure returns down (no interface, or
  // it is not up) or error, with the reason in last_error().
  IoStatus open(const std::string& interface, const CanSocketOptions& options) noexcept;
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }
  unsigned ifindex() const noexcept { return ifindex_; }

  // Sends one frame. On ENOBUFS (the queue is full) it waits for POLLOUT and
  // retries until retry_budget_ms has passed, then gives up (counted).
  IoStatus send(const CanFrame& frame, int retry_budget_ms, TxStats& stats) noexcept;

  // Waits up to timeout_ms for a frame (0: do not wait). Returns would_block
  // when none came; down when the interface went away.
  IoStatus receive(ReceivedFrame& out, int timeout_ms) noexcept;

  const std::string& last_error() const noexcept { return last_error_; }

 private:
  IoStatus fail(const char* what, int err) noexcept;

  int fd_ = -1;
  unsigned ifindex_ = 0;
  bool fd_frames_ = false;
  std::string last_error_;
};

}  // namespace mwd::drivers::can
