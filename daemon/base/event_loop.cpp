#include "daemon/base/event_loop.hpp"

#include <sys/epoll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "text/errno_text.hpp"

namespace mwd::daemon {

EventLoop::EventLoop() : epfd_(::epoll_create1(EPOLL_CLOEXEC)) {
  if (epfd_ < 0) throw std::runtime_error(std::string("epoll_create1: ") + text::errno_text(errno));
}

EventLoop::~EventLoop() {
  for (const auto& [fd, is_timer] : timers_) ::close(fd);
  ::close(epfd_);
}

void EventLoop::add(int fd, std::uint32_t events, Handler handler) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (::epoll_ctl(epfd_, EPOLL_CTL_ADD, fd, &ev) != 0)
    throw std::runtime_error(std::string("epoll_ctl add: ") + text::errno_text(errno));
  handlers_[fd] = std::move(handler);
}

void EventLoop::modify(int fd, std::uint32_t events) noexcept {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  ::epoll_ctl(epfd_, EPOLL_CTL_MOD, fd, &ev);
}

void EventLoop::remove(int fd) noexcept {
  ::epoll_ctl(epfd_, EPOLL_CTL_DEL, fd, nullptr);
  handlers_.erase(fd);
}

int EventLoop::add_timer(double period_s, std::function<void()> on_tick) {
  const int fd = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("timerfd_create: ") + text::errno_text(errno));
  itimerspec spec{};
  const auto sec = static_cast<time_t>(std::floor(period_s));
  const auto nsec = static_cast<long>((period_s - static_cast<double>(sec)) * 1e9);
  spec.it_interval = {sec, nsec};
  spec.it_value = spec.it_interval;
  ::timerfd_settime(fd, 0, &spec, nullptr);
  timers_[fd] = true;
  add(fd, EPOLLIN, [fd, tick = std::move(on_tick)](std::uint32_t) {
    std::uint64_t expirations;
    if (::read(fd, &expirations, sizeof expirations) == sizeof expirations) tick();
  });
  return fd;
}

void EventLoop::run() {
  running_ = true;
  std::vector<epoll_event> events(64);
  while (running_) {
    const int n = ::epoll_wait(epfd_, events.data(), static_cast<int>(events.size()), 1000);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("epoll_wait: ") + text::errno_text(errno));
    }
    for (int i = 0; i < n && running_; ++i) {
      const auto it = handlers_.find(events[static_cast<std::size_t>(i)].data.fd);
      if (it == handlers_.end()) continue;  // removed by an earlier handler in this batch
      Handler h = it->second;               // a handler may remove itself
      h(events[static_cast<std::size_t>(i)].events);
    }
  }
}

}  // namespace mwd::daemon
