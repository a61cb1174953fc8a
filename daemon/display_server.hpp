// The display socket: a Unix stream socket serving newline-delimited JSON
// to any number of rig-floor displays. Each client has a bounded outbound
// buffer; a client that cannot keep up is dropped and counted, so a slow or
// stuck display never delays processing or the other clients.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "daemon/base/event_loop.hpp"
#include "daemon/base/outbound_buffer.hpp"
#include "daemon/display_command.hpp"
#include "daemon/display_protocol.hpp"

namespace mwd::daemon {

struct DisplayConfig {
  std::string path = "/run/mwdd/display.sock";
  mode_t mode = 0660;
  std::string group;                          // "" = leave as created
  std::size_t client_buffer_bytes = 1 << 20;  // per client
  std::size_t max_clients = 64;
  std::size_t max_command_bytes = 4096;
};

class DisplayServer {
 public:
  // A command from a client; returns the reply line (with '\n') or "".
  using CommandHandler = std::function<std::string(const DisplayCommand&)>;
  using GreetingProvider = std::function<std::string()>;  // VERSION + STATUS on connect

  DisplayServer(EventLoop& loop, DisplayConfig config, CommandHandler on_command, GreetingProvider greeting);
  ~DisplayServer();

  // Start-up: creates the socket (removing a stale one) or throws std::runtime_error.
  void open();
  void close() noexcept;  // closes clients and removes the socket file

  // Queue a line to every client (SURVEY lines honour each client's watch rate).
  void broadcast(const OutputLine& line) noexcept;
  void broadcast(std::string_view text) noexcept;
  // Write what is queued; called once per loop iteration after broadcasting.
  void flush() noexcept;

  std::uint64_t clients() const noexcept { return clients_.size(); }
  // Called whenever a client connects, goes or changes its watch rate, with
  // the number of clients and the highest SURVEY rate any of them takes
  // (infinity when one is not throttled): how promptly lines must go out.
  using DemandListener = std::function<void(std::size_t clients, double max_rate_hz)>;
  void on_demand(DemandListener listener) { demand_listener_ = std::move(listener); }
  std::uint64_t clients_dropped() const noexcept { return dropped_; }
  std::uint64_t bad_commands() const noexcept { return bad_commands_; }
  std::uint64_t clients_accepted() const noexcept { return accepted_; }

 private:
  struct Client {
    explicit Client(std::size_t buffer_bytes) noexcept : out(buffer_bytes) {}
    int fd = -1;
    OutboundBuffer out;        // queued bytes, at most display.client_buffer_bytes
    std::string in;            // partial command line
    bool discarding = false;   // inside an over-long line
    bool read_closed = false;  // the client shut down its sending side
    double rate_hz = 0.0;
    std::int64_t last_survey_ns = 0;
    // Frames received before the client connected are not sent to it: a new
    // client starts with the live stream, not with the backlog the I/O loop
    // had not drained yet (FIT, VECTOR and STATION lines are sent whatever their age).
    std::int64_t connected_mono_ns = 0;
  };
  void accept_clients() noexcept;
  void on_client(int fd, std::uint32_t events) noexcept;
  bool queue(Client& c, std::string_view bytes) noexcept;  // false: dropped
  bool write_some(Client& c) noexcept;                     // false: dropped
  void handle_line(Client& c, std::string_view line) noexcept;
  void drop(int fd, bool overflow) noexcept;
  void report_demand() noexcept;

  EventLoop& loop_;
  DisplayConfig config_;
  CommandHandler on_command_;
  GreetingProvider greeting_;
  DemandListener demand_listener_;
  int listen_fd_ = -1;
  std::map<int, std::unique_ptr<Client>> clients_;
  std::uint64_t dropped_ = 0, bad_commands_ = 0, accepted_ = 0;
};

}  // namespace mwd::daemon
