#include "uplink/display_link.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "daemon/base/log.hpp"

namespace mwd::uplink {

namespace log = daemon::log;

DisplayLink::DisplayLink(std::string socket_path, Callbacks callbacks)
    : path_(std::move(socket_path)), cb_(std::move(callbacks)) {}

DisplayLink::~DisplayLink() {
  if (fd_ >= 0) ::close(fd_);
}

void DisplayLink::connect(double now) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    next_attempt_ = now + delay_s_;
    return;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path_.c_str(), std::min(path_.size(), sizeof addr.sun_path - 1));
  // A Unix socket connects at once or not at all (EAGAIN: mwdd's backlog is full; try later).
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd);
    if (!reported_) {
      log::warning("cannot reach mwdd's display socket " + path_ + ": " + std::strerror(e) +
                   "; retrying (surveys wait in mwdd's log)");
      reported_ = true;
    }
    next_attempt_ = now + delay_s_;
    delay_s_ = std::min(5.0, delay_s_ * 2.0);
    return;
  }
  fd_ = fd;
  delay_s_ = 0.5;
  reported_ = false;
  in_.clear();
  out_.clear();
  log::info("connected to mwdd's display socket " + path_);
  if (cb_.connected) cb_.connected();
}

void DisplayLink::drop(const std::string& why, double now) {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  in_.clear();
  out_.clear();
  next_attempt_ = now + delay_s_;
  log::warning("lost mwdd's display socket: " + why + "; reconnecting");
  reported_ = true;
  if (cb_.disconnected) cb_.disconnected(why);
}

void DisplayLink::read_lines(double now) {
  char buf[65536];
  for (int rounds = 0; rounds < 16 && fd_ >= 0; ++rounds) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0) return drop(std::strerror(errno), now);
    if (n == 0) return drop("mwdd closed the connection", now);
    in_.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = in_.find('\n', start)) != std::string::npos; start = nl + 1) {
      if (cb_.line) cb_.line(std::string_view(in_).substr(start, nl - start));
      if (fd_ < 0) return;  // the callback dropped us
    }
    in_.erase(0, start);
    if (in_.size() > kMaxLine) return drop("a line longer than 1 MiB: not mwdd's display protocol", now);
  }
}

void DisplayLink::write_out(double now) {
  while (!out_.empty() && fd_ >= 0) {
    const ssize_t n = ::send(fd_, out_.data(), out_.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) return drop(std::string("write: ") + std::strerror(errno), now);
    out_.erase(0, static_cast<std::size_t>(n));
  }
}

void DisplayLink::service(bool readable, bool writable, double now) {
  if (fd_ < 0) {
    if (now >= next_attempt_) connect(now);
    return;
  }
  if (readable) read_lines(now);
  if (fd_ >= 0 && (writable || !out_.empty())) write_out(now);
}

double DisplayLink::timeout(double now) const {
  if (fd_ >= 0) return 1.0;
  return std::max(0.0, next_attempt_ - now);
}

bool DisplayLink::send(std::string_view line) {
  if (fd_ < 0) return false;
  out_.append(line);
  return true;
}

}  // namespace mwd::uplink
