#include "daemon/plc/plc_server.hpp"

#include <unistd.h>

#include "daemon/base/log.hpp"
#include "daemon/plc/listen_socket.hpp"

namespace mwd::daemon::plc {

PlcServer::PlcServer(EventLoop& loop, PlcConfig config, PlcSources sources)
    : loop_(loop), config_(std::move(config)), sources_(std::move(sources)), image_(sources_, config_.map, counters_) {}

PlcServer::~PlcServer() { close(); }

namespace {
constexpr double kRetryPeriodS = 5.0;
}

void PlcServer::open() {
  const int inherited = inherited_plc_socket();
  bool ok = true;
  if (inherited >= 0 && !config_.tcp.enabled) {
    log::warning("the systemd socket 'plc' is ignored because plc.enabled = false");
    ::close(inherited);
  } else if (config_.tcp.enabled) {
    ok = open_tcp(inherited) && ok;
  }
  if (config_.rtu.enabled) ok = open_rtu() && ok;
  describe();
  if (!ok) retry_timer_fd_ = loop_.add_timer(kRetryPeriodS, [this] { retry(); });
}

bool PlcServer::open_tcp(int inherited_fd) noexcept {
  try {
    const ListenSocket ls = inherited_fd >= 0 ? ListenSocket{inherited_fd, true, "systemd socket 'plc'"}
                                              : open_listen_socket(config_.tcp.bind, config_.tcp.port);
    auto server = std::make_unique<PlcTcpServer>(loop_, config_.tcp, image_, counters_);
    server->open(ls.fd);
    tcp_ = std::move(server);
    tcp_what_ = "TCP " + (ls.inherited ? ls.description + " (port " + std::to_string(tcp_->port()) + ")"
                                       : config_.tcp.bind + ":" + std::to_string(tcp_->port()));
    if (!config_.tcp.allow_text.empty()) {
      std::string list;
      for (const std::string& a : config_.tcp.allow_text) list += (list.empty() ? "" : " ") + a;
      tcp_what_ += " allowing " + list;
    }
    return true;
  } catch (const std::exception& e) {
    log::limited(log::Level::error, "plc-listen", std::string(e.what()) + " (retrying every 5 s)");
    return false;
  }
}

bool PlcServer::open_rtu() noexcept {
  try {
    auto slave = std::make_unique<PlcRtuSlave>(loop_, config_.rtu, image_, counters_);
    slave->open();
    rtu_ = std::move(slave);
    rtu_what_ = "RTU " + config_.rtu.device + " slave " + std::to_string(config_.rtu.slave_id);
    return true;
  } catch (const std::exception& e) {
    log::limited(log::Level::error, "plc-rtu-open", std::string(e.what()) + " (retrying every 5 s)");
    return false;
  }
}

void PlcServer::retry() noexcept {
  bool ok = true;
  if (config_.tcp.enabled && !tcp_) ok = open_tcp(-1) && ok;
  if (config_.rtu.enabled && !rtu_) ok = open_rtu() && ok;
  try {
    describe();
  } catch (...) {
  }
  if (ok) {
    log::notice("PLC server: " + description_);
    loop_.remove(retry_timer_fd_);
    retry_timer_fd_ = -1;
  }
}

void PlcServer::describe() {
  std::string what = tcp_what_;
  if (!rtu_what_.empty()) what += (what.empty() ? "" : ", ") + rtu_what_;
  if (config_.tcp.enabled && !tcp_)
    what += std::string(what.empty() ? "" : ", ") + "TCP waiting for " + config_.tcp.bind + ":" +
            std::to_string(config_.tcp.port);
  if (config_.rtu.enabled && !rtu_)
    what += std::string(what.empty() ? "" : ", ") + "RTU waiting for " + config_.rtu.device;
  description_ = what.empty() ? "off" : what;
}

void PlcServer::close() noexcept {
  if (retry_timer_fd_ >= 0) {
    loop_.remove(retry_timer_fd_);
    retry_timer_fd_ = -1;
  }
  if (tcp_) tcp_->close();
  if (rtu_) rtu_->close();
  tcp_.reset();
  rtu_.reset();
}

}  // namespace mwd::daemon::plc
