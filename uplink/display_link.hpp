// mwd-uplink's connection to mwdd's display socket (docs/display-protocol.md):
// a non-blocking Unix stream socket, driven from the uplink's poll loop.
// Connects, reconnects with a delay growing from 0.5 s to 5 s while mwdd is
// away, splits what it reads into lines and writes the commands it is given.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <string_view>

#include "daemon/base/outbound_buffer.hpp"

namespace mwd::uplink {

class DisplayLink {
 public:
  struct Callbacks {
    std::function<void()> connected;
    std::function<void(const std::string& why)> disconnected;
    std::function<void(std::string_view line)> line;  // without its '\n'
  };

  DisplayLink(std::string socket_path, Callbacks callbacks);
  ~DisplayLink();
  DisplayLink(const DisplayLink&) = delete;
  DisplayLink& operator=(const DisplayLink&) = delete;

  int fd() const noexcept { return fd_; }
  bool wants_write() const noexcept { return !out_.empty(); }
  void service(bool readable, bool writable, double now);
  double timeout(double now) const;

  bool connected() const noexcept { return fd_ >= 0; }
  // Queues one command line (ending in '\n'); false when not connected (or
  // out of memory).
  bool send(std::string_view line);

  static constexpr std::size_t kMaxLine = 1 << 20;  // a longer line means the stream is not mwdd's

 private:
  void connect(double now);
  void drop(const std::string& why, double now);
  void read_lines(double now);
  void write_out(double now);

  std::string path_;
  Callbacks cb_;
  int fd_ = -1;
  std::string in_;
  // Unbounded, as it always was: the uplink queues a few short command lines
  // per survey, and only while connected (a drop discards them).
  daemon::OutboundBuffer out_{std::numeric_limits<std::size_t>::max()};
  double next_attempt_ = 0.0;
  double delay_s_ = 0.5;
  bool reported_ = false;  // the current outage has been logged
  // socket() itself fails (no descriptors left): logged once when it starts,
  // whether or not the outage it prolongs was logged already.
  bool socket_failing_ = false;
};

}  // namespace mwd::uplink
