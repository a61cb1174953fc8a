#include "daemon/wits/wits_output.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/log.hpp"
#include "text/errno_text.hpp"

namespace mwd::daemon {

void read_wits_config(ConfigReader& r, WitsConfig& c) {
  c.enabled = r.boolean("wits", "enabled", c.enabled);
  c.bind = r.string("wits", "bind", c.bind);
  c.port = static_cast<int>(r.integer("wits", "port", c.port, 0, 65535));
  c.serial_device = r.string("wits", "serial_device", c.serial_device);
  c.baud = static_cast<int>(r.integer("wits", "baud", c.baud, 1200, 115200));
  if (c.baud != 1200 && c.baud != 2400 && c.baud != 4800 && c.baud != 9600 && c.baud != 19200 && c.baud != 38400 &&
      c.baud != 57600 && c.baud != 115200)
    r.fail("wits", "baud", "must be a standard rate (1200 ... 115200)");
  c.interval_s = r.number("wits", "interval_s", c.interval_s, 0.1, 3600.0);
  c.max_clients = static_cast<std::size_t>(r.integer("wits", "max_clients", 4, 1, 64));
  const std::string north = r.string("wits", "north", "true");
  if (north == "true")
    c.record.north = WitsNorth::true_north;
  else if (north == "grid")
    c.record.north = WitsNorth::grid_north;
  else
    r.fail("wits", "north", "must be \"true\" or \"grid\"");
  c.record.decimals = static_cast<int>(r.integer("wits", "decimals", c.record.decimals, 0, 4));
  in_addr a{};
  if (::inet_pton(AF_INET, c.bind.c_str(), &a) != 1) r.fail("wits", "bind", "must be an IPv4 address");
  if (c.enabled && c.port == 0 && c.serial_device.empty())
    r.fail("wits", "enabled", "WITS output needs a port or a serial_device");
}

WitsOutput::WitsOutput(EventLoop& loop, WitsConfig config, std::function<Snapshot()> snapshot)
    : loop_(loop), config_(std::move(config)), snapshot_(std::move(snapshot)) {}

WitsOutput::~WitsOutput() { close(); }

namespace {
speed_t speed_of(int baud) {
  switch (baud) {
    case 1200: return B1200;
    case 2400: return B2400;
    case 4800: return B4800;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return B9600;
  }
}
}  // namespace

void WitsOutput::open_serial() {
  serial_fd_ = ::open(config_.serial_device.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (serial_fd_ < 0)
    throw std::runtime_error("wits.serial_device: cannot open " + config_.serial_device + ": " +
                             text::errno_text(errno));
  termios t{};
  if (::tcgetattr(serial_fd_, &t) == 0) {
    ::cfmakeraw(&t);
    ::cfsetospeed(&t, speed_of(config_.baud));
    ::cfsetispeed(&t, speed_of(config_.baud));
    t.c_cflag |= CLOCAL;
    ::tcsetattr(serial_fd_, TCSANOW, &t);
  }
}

void WitsOutput::open() {
  if (!config_.enabled) return;
  if (config_.port > 0) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw std::runtime_error(std::string("wits socket: ") + text::errno_text(errno));
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(config_.port));
    ::inet_pton(AF_INET, config_.bind.c_str(), &addr.sin_addr);
    if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 8) != 0)
      throw std::runtime_error("wits: cannot listen on " + config_.bind + ":" + std::to_string(config_.port) + ": " +
                               text::errno_text(errno));
    loop_.add(listen_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(); });
  }
  if (!config_.serial_device.empty()) open_serial();
  loop_.add_timer(config_.interval_s, [this] { tick(); });
}

void WitsOutput::close() noexcept {
  for (auto& [fd, pending] : clients_) {
    loop_.remove(fd);
    ::close(fd);
  }
  clients_.clear();
  if (listen_fd_ >= 0) {
    loop_.remove(listen_fd_);
    ::close(listen_fd_);
    listen_fd_ = -1;
  }
  if (serial_fd_ >= 0) {
    ::close(serial_fd_);
    serial_fd_ = -1;
  }
}

void WitsOutput::accept_clients() noexcept {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    if (clients_.size() >= config_.max_clients) {
      ::close(fd);
      continue;
    }
    clients_[fd] = {};
    // A recorder only listens; anything it sends is read and ignored, EOF closes.
    loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) {
      char buf[512];
      const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR) || (ev & (EPOLLHUP | EPOLLERR))) {
        loop_.remove(fd);
        ::close(fd);
        clients_.erase(fd);
      }
    });
  }
}

void WitsOutput::broadcast(const std::string& record) noexcept {
  for (auto it = clients_.begin(); it != clients_.end();) {
    const ssize_t n = ::send(it->first, record.data(), record.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(record.size())) {
      ++it;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      ++dropped_;  // the recorder is behind: this record is lost for it, the next one comes
      ++it;
      continue;
    }
    // A partial record would corrupt the stream: close, the recorder reconnects.
    loop_.remove(it->first);
    ::close(it->first);
    it = clients_.erase(it);
    ++dropped_;
  }
  if (serial_fd_ >= 0) {
    const ssize_t n = ::write(serial_fd_, record.data(), record.size());
    if (n != static_cast<ssize_t>(record.size())) {
      ++dropped_;
      log::limited(log::Level::warning, "wits-serial", "WITS0 serial output is behind; a record was dropped");
    }
  }
  ++records_;
}

void WitsOutput::tick() noexcept {
  const Snapshot s = snapshot_();
  if (s.frames == 0 || s.seq == last_seq_) return;  // nothing new: no stale repeats
  last_seq_ = s.seq;
  try {
    if (const auto rec = wits_survey_record(s, config_.record)) broadcast(*rec);
  } catch (...) {
  }
}

void WitsOutput::send_survey(const Snapshot& s, std::optional<double> depth_m) noexcept {
  try {
    if (const auto rec = wits_survey_record(s, config_.record, depth_m)) broadcast(*rec);
  } catch (...) {
  }
}

}  // namespace mwd::daemon
