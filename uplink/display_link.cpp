#include "uplink/display_link.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "daemon/base/log.hpp"
#include "text/errno_text.hpp"

namespace mwd::uplink {

namespace log = daemon::log;

DisplayLink::DisplayLink(std::string socket_path, Callbacks callbacks)
    : path_(std::move(socket_path)), cb_(std::move(callbacks)) {}

DisplayLink::~DisplayLink() {
  if (fd_ >= 0) ::close(fd_);
}

void DisplayLink::connect(double now) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {  // out of descriptors or memory: nothing to do but try again
    const int e = errno;
    if (!socket_failing_) {
      log::warning("cannot make a socket to reach mwdd's display socket " + path_ + ": " + text::errno_text(e) +
                   "; retrying (surveys wait in mwdd's log)");
      socket_failing_ = true;
      reported_ = true;
    }
    next_attempt_ = now + delay_s_;
    return;
  }
  socket_failing_ = false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path_.c_str(), std::min(path_.size(), sizeof addr.sun_path - 1));
  // A Unix socket connects at once or not at all (EAGAIN: mwdd's backlog is full; try later).
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd);
    if (!reported_) {
      log::warning("cannot reach mwdd's display socket " + path_ + ": " + text::errno_text(e) +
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
  out_.discard_queued();
  log::info("connected to mwdd's display socket " + path_);
  if (cb_.connected) cb_.connected();
}

void DisplayLink::drop(const std::string& why, double now) {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  in_.clear();
  out_.discard_queued();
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
    if (n < 0) return drop(text::errno_text(errno), now);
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
  const daemon::SendOutcome sent = out_.send_queued(fd_);
  if (sent.status == daemon::SendStatus::peer_gone) drop(std::string("write: ") + text::errno_text(sent.error), now);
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
  return out_.enqueue(line) == daemon::EnqueueStatus::queued;
}

}  // namespace mwd::uplink
