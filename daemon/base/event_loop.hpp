// The daemon's single I/O loop: epoll over the display socket and its
// clients, signalfd, timerfds, the pipeline's eventfd and, later, the PLC
// server. Handlers run on the loop thread only.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>

namespace mwd::daemon {

class EventLoop {
 public:
  using Handler = std::function<void(std::uint32_t events)>;

  EventLoop();  // throws std::runtime_error
  ~EventLoop();
  EventLoop(const EventLoop&) = delete;
  EventLoop& operator=(const EventLoop&) = delete;

  void add(int fd, std::uint32_t events, Handler handler);  // throws on failure
  void modify(int fd, std::uint32_t events) noexcept;
  void remove(int fd) noexcept;  // safe to call from inside a handler

  // A periodic timer (timerfd); returns its fd.
  int add_timer(double period_s, std::function<void()> on_tick);

  // Runs until stop(); returns after the current iteration.
  void run();
  void stop() noexcept { running_ = false; }

 private:
  int epfd_ = -1;
  bool running_ = false;
  std::unordered_map<int, Handler> handlers_;
  std::unordered_map<int, bool> timers_;
};

}  // namespace mwd::daemon
