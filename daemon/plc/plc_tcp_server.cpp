#include "daemon/plc/plc_tcp_server.hpp"
#include "daemon/send_pending.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "daemon/log.hpp"
#include "daemon/plc/listen_socket.hpp"
#include "daemon/plc/modbus_request.hpp"

namespace mwd::daemon::plc {

namespace {
constexpr int kClientSendBuffer = 16384;  // small, so a PLC that stops reading is noticed soon
constexpr std::size_t kReadChunk = 2048;  // per readiness event: one busy PLC cannot starve the loop
}  // namespace

PlcTcpServer::PlcTcpServer(EventLoop& loop, const PlcTcpConfig& config, const ImageSource& image,
                           PlcCounters& counters)
    : loop_(loop), config_(config), image_(image), counters_(counters) {}

PlcTcpServer::~PlcTcpServer() { close(); }

std::int64_t PlcTcpServer::now_ns() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void PlcTcpServer::open(int listen_fd) {
  listen_fd_ = listen_fd;
  loop_.add(listen_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(); });
  const double period = std::clamp(config_.idle_timeout_s / 4.0, 0.05, 1.0);
  idle_timer_fd_ = loop_.add_timer(period, [this] { close_idle(); });
}

void PlcTcpServer::close() noexcept {
  while (!clients_.empty()) drop(clients_.begin()->first);
  if (idle_timer_fd_ >= 0) {
    loop_.remove(idle_timer_fd_);  // the loop closes its timer fds when it goes
    idle_timer_fd_ = -1;
  }
  if (listen_fd_ >= 0) {
    loop_.remove(listen_fd_);
    ::close(listen_fd_);
    listen_fd_ = -1;
  }
}

std::uint16_t PlcTcpServer::port() const noexcept { return listen_fd_ >= 0 ? local_port(listen_fd_) : 0; }

void PlcTcpServer::accept_clients() noexcept {
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
        log::limited(log::Level::warning, "plc-accept", std::string("PLC accept: ") + std::strerror(errno));
      return;
    }
    if (clients_.size() >= config_.max_clients) {
      ::close(fd);
      ++counters_.refused;
      log::limited(log::Level::warning, "plc-refused",
                   "PLC connection refused: " + std::to_string(config_.max_clients) +
                       " PLCs connected already (plc.max_clients)");
      continue;
    }
    const int one = 1, sndbuf = kClientSendBuffer;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
    try {
      auto c = std::make_unique<Client>();
      c->fd = fd;
      c->last_request_ns = now_ns();
      clients_.emplace(fd, std::move(c));
      loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) { on_client(fd, ev); });
      ++counters_.accepted;
      counters_.clients = clients_.size();
    } catch (...) {
      clients_.erase(fd);
      ::close(fd);
    }
  }
}

void PlcTcpServer::drop(int fd) noexcept {
  const auto it = clients_.find(fd);
  if (it == clients_.end()) return;
  loop_.remove(fd);
  ::close(fd);
  clients_.erase(it);
  counters_.clients = clients_.size();
}

void PlcTcpServer::close_idle() noexcept {
  const std::int64_t limit = static_cast<std::int64_t>(config_.idle_timeout_s * 1e9);
  const std::int64_t now = now_ns();
  for (auto it = clients_.begin(); it != clients_.end();) {
    const int fd = it->first;
    const bool idle = now - it->second->last_request_ns > limit;
    ++it;
    if (idle) {
      ++counters_.idle_closed;
      log::limited(log::Level::info, "plc-idle", "PLC connection closed: no complete request within plc.idle_timeout_s");
      drop(fd);
    }
  }
}

bool PlcTcpServer::serve_frames(Client& c, const std::uint8_t* data, std::size_t n) noexcept {
  std::span<const std::uint8_t> in(data, n);
  while (!in.empty()) {
    in = in.subspan(c.framer.push(in));
    const MbapState st = c.framer.state();
    if (st == MbapState::need_more) continue;
    if (st != MbapState::frame) {
      ++counters_.bad_frames;
      log::limited(log::Level::warning, "plc-bad-frame",
                   st == MbapState::bad_protocol ? "PLC sent a frame with a protocol id other than 0: disconnected"
                                                 : "PLC sent a frame with an impossible MBAP length: disconnected");
      drop(c.fd);
      return false;
    }
    const auto adu = c.framer.frame();
    std::uint8_t reply[kMaxTcpAdu];
    bool exception = false;
    const std::size_t pdu_len = answer_request(
        MbapFramer::pdu(adu), [this](RegisterImage& img) { image_.build(img); }, reply + kMbapHeader, exception);
    // MBAP: same transaction id, protocol 0, length = unit id + PDU, same unit id.
    const std::size_t len = 1 + pdu_len;
    reply[0] = adu[0];
    reply[1] = adu[1];
    reply[2] = 0;
    reply[3] = 0;
    reply[4] = static_cast<std::uint8_t>(len >> 8);
    reply[5] = static_cast<std::uint8_t>(len & 0xFF);
    reply[6] = MbapFramer::unit_id(adu);
    c.framer.next();
    ++counters_.requests;
    if (exception) ++counters_.exceptions;
    c.last_request_ns = now_ns();
    if (c.out.size() - c.out_off + 6 + len > config_.max_pending_reply_bytes) {
      ++counters_.slow_readers_dropped;
      log::limited(log::Level::warning, "plc-slow-reader",
                   "PLC disconnected: it does not read its replies (plc.max_pending_reply_bytes)");
      drop(c.fd);
      return false;
    }
    if (c.out_off > 0 && c.out_off == c.out.size()) {
      c.out.clear();
      c.out_off = 0;
    }
    c.out.append(reinterpret_cast<const char*>(reply), 6 + len);
  }
  return true;
}

bool PlcTcpServer::write_some(Client& c) noexcept {
  switch (send_pending(c.fd, c.out, c.out_off)) {
    case SendResult::would_block:
      if (!c.want_write) {
        c.want_write = true;
        loop_.modify(c.fd, EPOLLIN | EPOLLRDHUP | EPOLLOUT);
      }
      return true;
    case SendResult::peer_gone:
      drop(c.fd);
      return false;
    case SendResult::done:
      break;
  }
  c.out.clear();
  c.out_off = 0;
  if (c.want_write) {
    c.want_write = false;
    loop_.modify(c.fd, EPOLLIN | EPOLLRDHUP);
  }
  return true;
}

void PlcTcpServer::on_client(int fd, std::uint32_t events) noexcept {
  const auto it = clients_.find(fd);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  if (events & EPOLLERR) {
    drop(fd);
    return;
  }
  if ((events & EPOLLOUT) && !write_some(c)) return;
  if (events & (EPOLLIN | EPOLLRDHUP | EPOLLHUP)) {
    std::uint8_t buf[kReadChunk];
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0) {  // the PLC closed; what it sent is answered already, and a half frame is dropped
      drop(fd);
      return;
    }
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) drop(fd);
      return;
    }
    if (!serve_frames(c, buf, static_cast<std::size_t>(n))) return;
    write_some(c);
  }
}

}  // namespace mwd::daemon::plc
