// Modbus-TCP server for PLCs on the daemon's epoll loop. Every socket is
// non-blocking and each connection has its own frame buffer, so a half-sent
// or malicious request from one PLC never holds up the others or the loop.
// On a rig LAN any device can connect, so no connection keeps a slot for
// free: the [plc] allow list is applied at accept, a connection must send a
// complete request soon after connecting and finish each request it starts
// (first_request_timeout_s, request_timeout_s), one address holds at most
// max_per_source connections, and when max_clients are open a new connection
// evicts one (peer_policy.hpp) instead of being refused.
// Replies (FC03/FC04 and exceptions) are encoded here rather than by
// libmodbus, whose modbus_reply() sends with a blocking-style send() and
// whose receive path waits in select() for a whole frame.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "daemon/base/event_loop.hpp"
#include "daemon/base/outbound_buffer.hpp"
#include "daemon/plc/image_source.hpp"
#include "daemon/plc/mbap_framer.hpp"
#include "daemon/plc/peer_policy.hpp"
#include "daemon/plc/plc_config.hpp"
#include "daemon/plc/plc_counters.hpp"

namespace mwd::daemon::plc {

class PlcTcpServer {
 public:
  PlcTcpServer(EventLoop& loop, const PlcTcpConfig& config, const ImageSource& image, PlcCounters& counters);
  ~PlcTcpServer();
  PlcTcpServer(const PlcTcpServer&) = delete;
  PlcTcpServer& operator=(const PlcTcpServer&) = delete;

  // Takes the listening fd (inherited or bound) and starts accepting.
  void open(int listen_fd);
  void close() noexcept;
  std::uint16_t port() const noexcept;

 private:
  struct Client {
    explicit Client(std::size_t max_pending_reply_bytes) : out(max_pending_reply_bytes) {}
    int fd = -1;
    PeerAddress peer;
    MbapFramer framer;
    OutboundBuffer out;  // replies the PLC has not read yet
    std::int64_t connected_ns = 0;
    std::int64_t last_request_ns = 0;   // 0: no complete request yet
    std::int64_t request_start_ns = 0;  // first byte of the partial request in the framer
  };
  void accept_clients() noexcept;
  // Makes room for a new connection from `peer`: false if it is to be refused.
  bool admit(const PeerAddress& peer) noexcept;
  void on_client(int fd, std::uint32_t events) noexcept;
  bool serve_frames(Client& c, const std::uint8_t* data, std::size_t n) noexcept;  // false: dropped
  bool write_some(Client& c) noexcept;                                             // false: dropped
  void drop(int fd) noexcept;
  void close_expired() noexcept;  // deadlines and the idle timeout
  std::int64_t now_ns() const noexcept;

  EventLoop& loop_;
  PlcTcpConfig config_;
  const ImageSource& image_;
  PlcCounters& counters_;
  int listen_fd_ = -1;
  int timer_fd_ = -1;
  AllowList allow_;
  std::map<int, std::unique_ptr<Client>> clients_;
};

}  // namespace mwd::daemon::plc
