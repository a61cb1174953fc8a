#include "daemon/display_server.hpp"
#include "drivers/clock.hpp"

#include <fcntl.h>
#include <grp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

#include "daemon/base/log.hpp"

namespace mwd::daemon {

namespace {

sockaddr_un unix_address(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path)
    throw std::runtime_error("display.socket path is too long (max " + std::to_string(sizeof addr.sun_path - 1) +
                             " bytes): " + path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

// A socket file left by a crashed daemon is removed; one that answers belongs
// to a running daemon and is an error.
void remove_stale_socket(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;
  if (!S_ISSOCK(st.st_mode)) throw std::runtime_error(path + " exists and is not a socket");
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const sockaddr_un addr = unix_address(path);
  const bool alive = probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  if (probe >= 0) ::close(probe);
  if (alive) throw std::runtime_error(path + " is in use by a running mwdd");
  ::unlink(path.c_str());
}

}  // namespace

DisplayServer::DisplayServer(EventLoop& loop, DisplayConfig config, CommandHandler on_command,
                             GreetingProvider greeting)
    : loop_(loop), config_(std::move(config)), on_command_(std::move(on_command)), greeting_(std::move(greeting)) {}

DisplayServer::~DisplayServer() { close(); }

void DisplayServer::open() {
  remove_stale_socket(config_.path);
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("display socket: ") + std::strerror(errno));
  const sockaddr_un addr = unix_address(config_.path);
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    throw std::runtime_error("cannot bind display socket " + config_.path + ": " + std::strerror(errno));
  if (!config_.group.empty()) {
    const group* g = ::getgrnam(config_.group.c_str());
    if (!g) throw std::runtime_error("display.group: no such group '" + config_.group + "'");
    // Under systemd the socket already has the service's group: no chown()
    // needed, so the unit can keep chown() out of its system-call filter.
    struct stat st {};
    if (::stat(config_.path.c_str(), &st) != 0 || st.st_gid != g->gr_gid) {
      if (::chown(config_.path.c_str(), static_cast<uid_t>(-1), g->gr_gid) != 0)
        throw std::runtime_error("cannot give " + config_.path + " to group " + config_.group + ": " +
                                 std::strerror(errno));
    }
  }
  if (::chmod(config_.path.c_str(), config_.mode) != 0)
    throw std::runtime_error("cannot chmod " + config_.path + ": " + std::strerror(errno));
  if (::listen(listen_fd_, 64) != 0) throw std::runtime_error(std::string("listen: ") + std::strerror(errno));
  loop_.add(listen_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(); });
}

void DisplayServer::close() noexcept {
  while (!clients_.empty()) drop(clients_.begin()->first, false);
  if (listen_fd_ >= 0) {
    loop_.remove(listen_fd_);
    ::close(listen_fd_);
    listen_fd_ = -1;
    ::unlink(config_.path.c_str());
  }
}

void DisplayServer::accept_clients() noexcept {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EAGAIN && errno != EINTR)
        log::limited(log::Level::warning, "accept", std::string("display accept: ") + std::strerror(errno));
      return;
    }
    if (clients_.size() >= config_.max_clients) {
      char buf[160];
      const std::size_t n = format_error("too many display clients", "", buf, sizeof buf);
      ssize_t unused = ::send(fd, buf, n, MSG_NOSIGNAL | MSG_DONTWAIT);
      (void)unused;
      ::close(fd);
      ++dropped_;
      continue;
    }
    try {
      auto c = std::make_unique<Client>(config_.client_buffer_bytes);
      c->fd = fd;
      c->connected_mono_ns = monotonic_ns();
      if (!c->out.reserve_bytes(4096)) throw std::bad_alloc();
      Client& ref = *c;
      clients_.emplace(fd, std::move(c));
      loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) { on_client(fd, ev); });
      ++accepted_;
      report_demand();
      if (queue(ref, greeting_())) write_some(ref);
    } catch (...) {
      clients_.erase(fd);
      ::close(fd);
      report_demand();
    }
  }
}

void DisplayServer::report_demand() noexcept {
  if (!demand_listener_) return;
  double max_rate = 0.0;
  for (const auto& [fd, c] : clients_)
    max_rate = std::max(max_rate, c->rate_hz > 0.0 ? c->rate_hz : std::numeric_limits<double>::infinity());
  demand_listener_(clients_.size(), max_rate);
}

void DisplayServer::drop(int fd, bool overflow) noexcept {
  const auto it = clients_.find(fd);
  if (it == clients_.end()) return;
  loop_.remove(fd);
  ::close(fd);
  clients_.erase(it);
  report_demand();
  if (overflow) {
    ++dropped_;
    log::limited(log::Level::warning, "client-dropped",
                 "display client dropped: its outbound buffer is full (it is not reading)");
  }
}

bool DisplayServer::queue(Client& c, std::string_view bytes) noexcept {
  EnqueueStatus st = c.out.enqueue(bytes);
  if (st == EnqueueStatus::over_limit) {
    // Full: the client may have read since the last flush (a long drain of
    // the output ring queues many lines before the loop sees EPOLLOUT), so
    // try the socket once before calling it stuck.
    if (!write_some(c)) return false;  // peer gone: already dropped
    st = c.out.enqueue(bytes);
  }
  if (st != EnqueueStatus::queued) {  // still full, or no memory for it
    drop(c.fd, true);
    return false;
  }
  return true;
}

bool DisplayServer::write_some(Client& c) noexcept {
  const SendOutcome sent = c.out.send_queued(c.fd);
  if (sent.status == SendStatus::peer_gone) {
    drop(c.fd, false);
    return false;
  }
  if (sent.interest_changed) {
    const std::uint32_t read = c.read_closed ? 0u : (EPOLLIN | EPOLLRDHUP);
    loop_.modify(c.fd, c.out.wants_writable() ? (read | EPOLLOUT) : read);
  }
  return true;
}

// queue() may drop (erase) the client it is given; std::map keeps the other
// iterators valid, so each loop steps to the next one before queueing.
void DisplayServer::broadcast(const OutputLine& line) noexcept {
  const std::string_view text(line.text, line.len);
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = *it->second;
    ++it;
    if ((line.cls == LineClass::survey || line.cls == LineClass::sweep) && line.mono_ns < c.connected_mono_ns) continue;
    if (line.cls == LineClass::survey && c.rate_hz > 0.0) {
      const auto min_gap = static_cast<std::int64_t>(1e9 / c.rate_hz);
      if (c.last_survey_ns != 0 && line.mono_ns - c.last_survey_ns < min_gap) continue;
      c.last_survey_ns = line.mono_ns;
    }
    queue(c, text);
  }
}

void DisplayServer::broadcast(std::string_view text) noexcept {
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = *it->second;
    ++it;
    queue(c, text);
  }
}

void DisplayServer::flush() noexcept {
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = *it->second;
    ++it;
    // Clients waiting for EPOLLOUT too: during a burst the loop drains the
    // output ring before it next looks at epoll, and their sockets may have
    // room again by now (a send that finds none costs one EAGAIN).
    if (!c.out.empty()) write_some(c);
  }
}

void DisplayServer::handle_line(Client& c, std::string_view line) noexcept {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.empty()) return;
  const ParsedCommand p = parse_display_command(line);
  char buf[512];
  if (!p.ok) {
    ++bad_commands_;
    const std::size_t n = format_error("bad command", p.error, buf, sizeof buf);
    if (n) queue(c, {buf, n});
    return;
  }
  if (p.command.kind == DisplayCommand::Kind::watch) {
    c.rate_hz = p.command.rate_hz;
    c.last_survey_ns = 0;
    report_demand();
  }
  try {
    const std::string reply = on_command_(p.command);
    if (!reply.empty()) queue(c, reply);
  } catch (...) {
    const std::size_t n = format_error("command failed", "", buf, sizeof buf);
    if (n) queue(c, {buf, n});
  }
}

void DisplayServer::on_client(int fd, std::uint32_t events) noexcept {
  auto it = clients_.find(fd);
  if (it == clients_.end()) return;
  Client* c = it->second.get();
  if (events & (EPOLLHUP | EPOLLERR)) {  // both directions gone
    drop(fd, false);
    return;
  }
  if (events & EPOLLOUT) {
    if (!write_some(*c)) return;
  }
  if (!c->read_closed && (events & (EPOLLIN | EPOLLRDHUP))) {
    char buf[4096];
    while (true) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0) {
        // The client shut down its sending side (e.g. `socat -` at the end of
        // its input) but may still be reading: keep sending, stop reading.
        // A partial command line is discarded.
        c->read_closed = true;
        c->in.clear();
        loop_.modify(fd, c->out.wants_writable() ? EPOLLOUT : 0u);
        break;
      }
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        drop(fd, false);
        return;
      }
      if (n < 0) break;
      std::string_view data(buf, static_cast<std::size_t>(n));
      while (!data.empty()) {
        const std::size_t nl = data.find('\n');
        const std::string_view part = data.substr(0, nl);
        if (c->discarding) {
          if (nl != std::string_view::npos) c->discarding = false;
        } else if (c->in.size() + part.size() > config_.max_command_bytes) {
          ++bad_commands_;
          char e[256];
          const std::size_t len = format_error("command line too long", "", e, sizeof e);
          c->in.clear();
          c->discarding = nl == std::string_view::npos;
          if (len && !queue(*c, {e, len})) return;
        } else if (nl == std::string_view::npos) {
          c->in.append(part);
        } else {
          c->in.append(part);
          const std::string line = std::move(c->in);
          c->in.clear();
          handle_line(*c, line);
          if (clients_.find(fd) == clients_.end()) return;  // dropped while replying
        }
        data = nl == std::string_view::npos ? std::string_view{} : data.substr(nl + 1);
      }
    }
    write_some(*c);
  }
}

}  // namespace mwd::daemon
