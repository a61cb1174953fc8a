#include "daemon/plc/plc_tcp_server.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "daemon/base/log.hpp"
#include "daemon/plc/listen_socket.hpp"
#include "daemon/plc/modbus_request.hpp"
#include "text/errno_text.hpp"

namespace mwd::daemon::plc {

namespace {
constexpr int kClientSendBuffer = 16384;  // small, so a PLC that stops reading is noticed soon
constexpr std::size_t kReadChunk = 2048;  // per readiness event: one busy PLC cannot starve the loop
}  // namespace

PlcTcpServer::PlcTcpServer(EventLoop& loop, const PlcTcpConfig& config, const ImageSource& image, PlcCounters& counters)
    : loop_(loop), config_(config), image_(image), counters_(counters), allow_(config.allow) {}

PlcTcpServer::~PlcTcpServer() { close(); }

std::int64_t PlcTcpServer::now_ns() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void PlcTcpServer::open(int listen_fd) {
  listen_fd_ = listen_fd;
  loop_.add(listen_fd_, EPOLLIN, [this](std::uint32_t) { accept_clients(); });
  const double shortest =
      std::min({config_.idle_timeout_s, config_.first_request_timeout_s, config_.request_timeout_s});
  timer_fd_ = loop_.add_timer(std::clamp(shortest / 4.0, 0.05, 1.0), [this] { close_expired(); });
}

void PlcTcpServer::close() noexcept {
  while (!clients_.empty()) drop(clients_.begin()->first);
  if (timer_fd_ >= 0) {
    loop_.remove(timer_fd_);  // the loop closes its timer fds when it goes
    timer_fd_ = -1;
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
    sockaddr_storage addr{};
    socklen_t addr_len = sizeof addr;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &addr_len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK)
        log::limited(log::Level::warning, "plc-accept", std::string("PLC accept: ") + text::errno_text(errno));
      return;
    }
    const PeerAddress peer = peer_address(addr);
    if (!allow_.allows(peer)) {
      ::close(fd);
      ++counters_.refused;
      log::limited(log::Level::warning, "plc-not-allowed",
                   "PLC connection from " + to_string(peer) + " refused: not in plc.allow");
      continue;
    }
    if (!admit(peer)) {
      ::close(fd);
      continue;
    }
    const int one = 1, sndbuf = kClientSendBuffer;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
    try {
      auto c = std::make_unique<Client>(config_.max_pending_reply_bytes);
      c->fd = fd;
      c->peer = peer;
      c->connected_ns = now_ns();
      clients_.emplace(fd, std::move(c));
      loop_.add(fd, EPOLLIN | EPOLLRDHUP, [this, fd](std::uint32_t ev) { on_client(fd, ev); });
      ++counters_.accepted;
      counters_.clients = clients_.size();
    } catch (...) {
      clients_.erase(fd);
      ::close(fd);
      counters_.clients = clients_.size();
    }
  }
}

bool PlcTcpServer::admit(const PeerAddress& peer) noexcept {
  try {
    std::vector<ConnectionView> views;
    std::vector<int> fds;
    std::vector<std::size_t> same;
    views.reserve(clients_.size());
    for (const auto& [fd, c] : clients_) {
      if (c->peer == peer) same.push_back(views.size());
      views.push_back({c->peer, c->connected_ns, c->last_request_ns});
      fds.push_back(fd);
    }
    const auto describe = [&](const Eviction& e) {
      const ConnectionView& v = views[e.index];
      return e.reason == EvictReason::never_requested
                 ? "it had sent no complete request in " + std::to_string((now_ns() - v.connected_ns) / 1'000'000) +
                       " ms"
                 : "idle for " + std::to_string((now_ns() - v.last_request_ns) / 1'000'000) + " ms";
    };
    if (same.size() >= config_.max_per_source) {
      const Eviction e = choose_replacement(views, same);
      ++counters_.replaced;
      log::limited(log::Level::notice, "plc-replaced",
                   "PLC connection from " + to_string(peer) + " closed for a newer one from the same address (" +
                       describe(e) + "; plc.max_per_source = " + std::to_string(config_.max_per_source) + ")");
      drop(fds[e.index]);
    } else if (clients_.size() >= config_.max_clients) {
      const Eviction e = choose_eviction(views, peer);
      ++counters_.evicted;
      log::limited(log::Level::warning, "plc-evicted",
                   "PLC connection from " + to_string(views[e.index].peer) + " evicted for one from " +
                       to_string(peer) + " (" + describe(e) +
                       "; plc.max_clients = " + std::to_string(config_.max_clients) + " reached)");
      drop(fds[e.index]);
    }
    return true;
  } catch (...) {  // no memory for the bookkeeping: refuse this one, keep the others
    return false;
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

void PlcTcpServer::close_expired() noexcept {
  const auto ns = [](double s) { return static_cast<std::int64_t>(s * 1e9); };
  const std::int64_t idle = ns(config_.idle_timeout_s), first = ns(config_.first_request_timeout_s),
                     request = ns(config_.request_timeout_s);
  const std::int64_t now = now_ns();
  for (auto it = clients_.begin(); it != clients_.end();) {
    const Client& c = *it->second;
    const int fd = it->first;
    ++it;
    const char* why = nullptr;
    bool deadline = true;
    if (c.framer.partial() && now - c.request_start_ns > request) {
      why = "a request begun and not completed within plc.request_timeout_s";
    } else if (c.last_request_ns == 0 && now - c.connected_ns > first) {
      why = "no complete request within plc.first_request_timeout_s of connecting";
    } else if (c.last_request_ns != 0 && now - c.last_request_ns > idle) {
      why = "no request within plc.idle_timeout_s";
      deadline = false;
    }
    if (!why) continue;
    if (deadline)
      ++counters_.deadline_closed;
    else
      ++counters_.idle_closed;
    log::limited(log::Level::info, deadline ? "plc-deadline" : "plc-idle",
                 "PLC connection from " + to_string(c.peer) + " closed: " + why);
    drop(fd);
  }
}

bool PlcTcpServer::serve_frames(Client& c, const std::uint8_t* data, std::size_t n) noexcept {
  std::span<const std::uint8_t> in(data, n);
  const std::int64_t now = now_ns();
  while (!in.empty()) {
    if (!c.framer.partial()) c.request_start_ns = now;  // this byte begins a request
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
    c.last_request_ns = now;
    switch (c.out.enqueue({reinterpret_cast<const char*>(reply), 6 + len})) {
      case EnqueueStatus::queued: break;
      case EnqueueStatus::over_limit:
        ++counters_.slow_readers_dropped;
        log::limited(log::Level::warning, "plc-slow-reader",
                     "PLC disconnected: it does not read its replies (plc.max_pending_reply_bytes)");
        drop(c.fd);
        return false;
      case EnqueueStatus::no_memory: drop(c.fd); return false;
    }
  }
  return true;
}

bool PlcTcpServer::write_some(Client& c) noexcept {
  const SendOutcome sent = c.out.send_queued(c.fd);
  if (sent.status == SendStatus::peer_gone) {
    drop(c.fd);
    return false;
  }
  if (sent.interest_changed) loop_.modify(c.fd, EPOLLIN | EPOLLRDHUP | (c.out.wants_writable() ? EPOLLOUT : 0u));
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
