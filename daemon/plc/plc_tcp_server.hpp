// Modbus-TCP server for PLCs on the daemon's epoll loop. Every socket is
// non-blocking and each connection has its own frame buffer, so a half-sent
// or malicious request from one PLC never holds up the others or the loop.
// Replies (FC03/FC04 and exceptions) are encoded here rather than by
// libmodbus, whose modbus_reply() sends with a blocking-style send() and
// whose receive path waits in select() for a whole frame.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "daemon/event_loop.hpp"
#include "daemon/plc/image_source.hpp"
#include "daemon/plc/mbap_framer.hpp"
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
    int fd = -1;
    MbapFramer framer;
    std::string out;
    std::size_t out_off = 0;
    bool want_write = false;
    std::int64_t last_request_ns = 0;  // or connect time
  };
  void accept_clients() noexcept;
  void on_client(int fd, std::uint32_t events) noexcept;
  bool serve_frames(Client& c, const std::uint8_t* data, std::size_t n) noexcept;  // false: dropped
  bool write_some(Client& c) noexcept;  // false: dropped
  void drop(int fd) noexcept;
  void close_idle() noexcept;
  std::int64_t now_ns() const noexcept;

  EventLoop& loop_;
  PlcTcpConfig config_;
  const ImageSource& image_;
  PlcCounters& counters_;
  int listen_fd_ = -1;
  int idle_timer_fd_ = -1;
  std::map<int, std::unique_ptr<Client>> clients_;
};

}  // namespace mwd::daemon::plc
