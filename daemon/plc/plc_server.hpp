// The PLC register server: the register map over Modbus TCP (bound, or the
// systemd socket named "plc") and, when configured, as a Modbus-RTU slave on
// a serial port. Runs on the daemon's event loop; docs/plc-registers.md.
#pragma once

#include <memory>
#include <string>

#include "daemon/base/event_loop.hpp"
#include "daemon/plc/image_source.hpp"
#include "daemon/plc/plc_config.hpp"
#include "daemon/plc/plc_counters.hpp"
#include "daemon/plc/plc_rtu_slave.hpp"
#include "daemon/plc/plc_sources.hpp"
#include "daemon/plc/plc_tcp_server.hpp"

namespace mwd::daemon::plc {

class PlcServer {
 public:
  PlcServer(EventLoop& loop, PlcConfig config, PlcSources sources);
  ~PlcServer();
  PlcServer(const PlcServer&) = delete;
  PlcServer& operator=(const PlcServer&) = delete;

  // Start-up: listens (or takes the systemd socket) and opens the serial
  // port as configured. A port that cannot be bound or opened (in use, an
  // adapter not plugged in) is logged and retried every few seconds: the
  // survey and the other outputs never depend on the PLC side.
  void open();
  void close() noexcept;

  const PlcCounters& counters() const noexcept { return counters_; }
  std::uint16_t tcp_port() const noexcept { return tcp_ ? tcp_->port() : 0; }
  // "TCP 127.0.0.1:1502, RTU /dev/ttyS1 slave 1" or "off", for the start-up line.
  const std::string& description() const noexcept { return description_; }

 private:
  bool open_tcp(int inherited_fd) noexcept;  // false: retry later
  bool open_rtu() noexcept;
  void retry() noexcept;
  void describe();

  EventLoop& loop_;
  PlcConfig config_;
  PlcSources sources_;
  PlcCounters counters_;
  ImageSource image_;
  std::unique_ptr<PlcTcpServer> tcp_;
  std::unique_ptr<PlcRtuSlave> rtu_;
  std::string description_ = "off";
  std::string tcp_what_, rtu_what_;
  int retry_timer_fd_ = -1;
};

}  // namespace mwd::daemon::plc
