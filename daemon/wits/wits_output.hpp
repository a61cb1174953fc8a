// Sends WITS0 record 07 at a configured interval to the rig's data recorder:
// to every client of a TCP port and/or down a serial line. Non-blocking on
// the I/O loop: a receiver that cannot keep up loses records (counted), it
// never holds up the daemon.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "daemon/base/event_loop.hpp"
#include "daemon/base/snapshot.hpp"
#include "daemon/wits/wits_record.hpp"

namespace mwd::daemon {

class ConfigReader;

struct WitsConfig {
  bool enabled = false;
  std::string bind = "127.0.0.1";
  int port = 0;               // 0: no TCP output
  std::string serial_device;  // "": no serial output
  int baud = 9600;
  double interval_s = 1.0;
  std::size_t max_clients = 4;
  WitsRecordOptions record;
};
// Reads [wits]; errors name file, line and key.
void read_wits_config(ConfigReader& r, WitsConfig& c);

class WitsOutput {
 public:
  WitsOutput(EventLoop& loop, WitsConfig config, std::function<Snapshot()> snapshot);
  ~WitsOutput();

  void open();  // start-up: throws std::runtime_error (bad port, device)
  void close() noexcept;

  // Sends a record now (a station survey, with depth when known).
  void send_survey(const Snapshot& s, std::optional<double> depth_m) noexcept;

  std::uint64_t records_sent() const noexcept { return records_; }
  std::uint64_t records_dropped() const noexcept { return dropped_; }
  std::uint64_t clients() const noexcept { return clients_.size(); }

 private:
  void tick() noexcept;
  void broadcast(const std::string& record) noexcept;
  void accept_clients() noexcept;
  void open_serial();

  EventLoop& loop_;
  WitsConfig config_;
  std::function<Snapshot()> snapshot_;
  int listen_fd_ = -1;
  int serial_fd_ = -1;
  std::map<int, std::string> clients_;  // fd -> unsent bytes
  std::uint64_t records_ = 0, dropped_ = 0, last_seq_ = ~0ull;
};

}  // namespace mwd::daemon
