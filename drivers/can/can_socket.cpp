#include "drivers/can/can_socket.hpp"
#include "drivers/clock.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

namespace mwd::drivers::can {
namespace {

bool is_down_errno(int err) noexcept { return err == ENETDOWN || err == ENODEV || err == ENXIO; }

int ms_left(std::int64_t deadline_mono_ns) noexcept {
  const std::int64_t left = deadline_mono_ns - clock_ns(CLOCK_MONOTONIC);
  if (left <= 0) return 0;
  return static_cast<int>((left + 999'999) / 1'000'000);
}

}  // namespace

const char* to_string(IoStatus s) noexcept {
  switch (s) {
    case IoStatus::ok: return "ok";
    case IoStatus::would_block: return "would-block";
    case IoStatus::down: return "down";
    case IoStatus::error: return "error";
  }
  return "unknown";
}

InterfaceInfo query_interface(const std::string& name) noexcept {
  InterfaceInfo info;
  if (name.empty() || name.size() >= IFNAMSIZ) return info;
  info.index = if_nametoindex(name.c_str());
  if (info.index == 0) return info;
  // Any datagram socket will do for the interface ioctls; AF_CAN may be missing.
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return info;
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name.c_str(), name.size());
  if (ioctl(s, SIOCGIFFLAGS, &ifr) == 0) info.up = (ifr.ifr_flags & IFF_UP) != 0;
  if (ioctl(s, SIOCGIFMTU, &ifr) == 0) info.mtu = ifr.ifr_mtu;
  if (ioctl(s, SIOCGIFHWADDR, &ifr) == 0) info.is_can = ifr.ifr_hwaddr.sa_family == ARPHRD_CAN;
  ::close(s);
  return info;
}

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      ifindex_(other.ifindex_),
      fd_frames_(other.fd_frames_),
      last_error_(std::move(other.last_error_)) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    ifindex_ = other.ifindex_;
    fd_frames_ = other.fd_frames_;
    last_error_ = std::move(other.last_error_);
  }
  return *this;
}

void CanSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ifindex_ = 0;
}

IoStatus CanSocket::fail(const char* what, int err) noexcept {
  try {
    last_error_ = std::string(what) + ": " + std::strerror(err);
  } catch (...) {
  }
  return is_down_errno(err) ? IoStatus::down : IoStatus::error;
}

IoStatus CanSocket::open(const std::string& interface, const CanSocketOptions& options) noexcept {
  close();
  const InterfaceInfo info = query_interface(interface);
  if (info.index == 0) {
    last_error_ = "interface " + interface + " not found";
    return IoStatus::down;
  }
  if (!info.is_can) {
    last_error_ = "interface " + interface + " is not a CAN interface";
    return IoStatus::error;
  }
  if (!info.up) {
    last_error_ = "interface " + interface + " is down";
    return IoStatus::down;
  }
  if (options.fd && info.mtu != static_cast<int>(CANFD_MTU)) {
    last_error_ = "interface " + interface + " is not CAN FD capable (MTU " + std::to_string(info.mtu) + ")";
    return IoStatus::error;
  }
  const int s = ::socket(AF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return fail("socket(AF_CAN, CAN_RAW)", errno);
  fd_ = s;

  std::vector<can_filter> filters;
  filters.reserve(options.receive_ids.size());
  for (std::uint32_t id : options.receive_ids)
    filters.push_back({id & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
  // No ids at all means "nothing": an empty filter list would admit everything.
  const socklen_t flen = static_cast<socklen_t>(filters.size() * sizeof(can_filter));
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters.empty() ? nullptr : filters.data(), flen) != 0) {
    const int e = errno;
    close();
    return fail("setsockopt(CAN_RAW_FILTER)", e);
  }
  can_err_mask_t err_mask = options.error_mask;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    const int e = errno;
    close();
    return fail("setsockopt(CAN_RAW_ERR_FILTER)", e);
  }
  const int on = 1;
  if (setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0 ||
      setsockopt(s, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
    const int e = errno;
    close();
    return fail("setsockopt(SO_RXQ_OVFL/SO_TIMESTAMP)", e);
  }
  fd_frames_ = options.fd;
  if (options.fd && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
    const int e = errno;
    close();
    return fail("setsockopt(CAN_RAW_FD_FRAMES)", e);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(info.index);
  if (bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close();
    return fail(("bind(" + interface + ")").c_str(), e);
  }
  ifindex_ = info.index;
  last_error_.clear();
  return IoStatus::ok;
}

IoStatus CanSocket::send(const CanFrame& frame, int retry_budget_ms, TxStats& stats) noexcept {
  if (fd_ < 0) return IoStatus::down;
  canfd_frame raw{};
  raw.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.remote) raw.can_id |= CAN_RTR_FLAG;
  const std::size_t max_len = frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  raw.len = static_cast<std::uint8_t>(frame.len > max_len ? max_len : frame.len);
  std::memcpy(raw.data, frame.data.data(), raw.len);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  if (frame.fd && !fd_frames_) {
    ++stats.errors;
    last_error_ = "CAN FD frame on a classic socket";
    return IoStatus::error;
  }

  const std::int64_t deadline = clock_ns(CLOCK_MONOTONIC) + static_cast<std::int64_t>(retry_budget_ms) * 1'000'000;
  for (;;) {
    const ssize_t n = ::write(fd_, &raw, size);
    if (n == static_cast<ssize_t>(size)) return IoStatus::ok;
    const int e = n < 0 ? errno : EIO;
    if (e == EINTR) continue;
    if (e != ENOBUFS && e != EAGAIN) {
      ++stats.errors;
      return fail("write", e);
    }
    // The device queue is full. CAN_RAW often reports POLLOUT although the
    // queue is still full, so the wait is bounded both ways: poll, then a
    // short sleep, until the budget is spent.
    const int left = ms_left(deadline);
    if (left <= 0) {
      ++stats.errors;
      return fail("write (retry budget spent)", e);
    }
    ++stats.retries;
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, left < 1 ? 1 : (left > 5 ? 5 : left));
    if ((p.revents & POLLOUT) != 0) {
      timespec pause{0, 200'000};  // 0.2 ms: lets the queue drain a little
      nanosleep(&pause, nullptr);
    }
  }
}

IoStatus CanSocket::receive(ReceivedFrame& out, int timeout_ms) noexcept {
  if (fd_ < 0) return IoStatus::down;
  if (timeout_ms > 0) {
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0) return errno == EINTR ? IoStatus::would_block : fail("poll", errno);
    if (r == 0) return IoStatus::would_block;
  }
  canfd_frame raw{};
  iovec iov{&raw, sizeof raw};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    const int e = errno;
    if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR) return IoStatus::would_block;
    return fail("recvmsg", e);
  }
  const std::int64_t mono_now = clock_ns(CLOCK_MONOTONIC);
  const std::int64_t utc_now = clock_ns(CLOCK_REALTIME);
  out = ReceivedFrame{};
  out.utc_ns = utc_now;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      out.utc_ns = static_cast<std::int64_t>(tv.tv_sec) * 1'000'000'000 + static_cast<std::int64_t>(tv.tv_usec) * 1000;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&out.kernel_drops, CMSG_DATA(c), sizeof out.kernel_drops);
      out.has_drop_count = true;
    }
  }
  // The kernel stamps in CLOCK_REALTIME only; carry its age over to the
  // monotonic clock (never later than now, whatever the wall clock did).
  std::int64_t age = utc_now - out.utc_ns;
  if (age < 0) age = 0;
  out.mono_ns = mono_now - age;

  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
    last_error_ = "short read of " + std::to_string(n) + " bytes";
    return IoStatus::error;
  }
  CanFrame& f = out.frame;
  f.fd = n == static_cast<ssize_t>(CANFD_MTU);
  f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  f.remote = (raw.can_id & CAN_RTR_FLAG) != 0;
  out.is_error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.id = out.is_error ? (raw.can_id & CAN_ERR_MASK) : (raw.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  const std::size_t max_len = f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  f.len = static_cast<std::uint8_t>(raw.len > max_len ? max_len : raw.len);
  std::memcpy(f.data.data(), raw.data, f.len);
  return IoStatus::ok;
}

}  // namespace mwd::drivers::can
