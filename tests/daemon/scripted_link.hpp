// A ToolLink for the pipeline's tests: it delivers frames only as the test
// releases them, so a test knows how many are on their way. Its poll()
// allocates nothing (the allocation test counts the pipeline's threads).
#pragma once

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>

#include "drivers/tool_link.hpp"

namespace mwd::test {

class ScriptedLink final : public drivers::ToolLink {
 public:
  // Each frame's counts: a rejected survey (zero gravity) or a valid one.
  explicit ScriptedLink(bool valid_frames) noexcept : valid_(valid_frames) {}

  // Lets `n` more frames out (any thread).
  void release(std::uint64_t n) noexcept { released_.fetch_add(n, std::memory_order_release); }
  std::uint64_t delivered() const noexcept { return delivered_.load(std::memory_order_acquire); }

  bool open(std::string&) override {
    state_ = drivers::LinkState::up;
    return true;
  }
  std::size_t poll(std::span<drivers::RawFrame> out, int max_wait_ms) noexcept override {
    const std::uint64_t done = delivered_.load(std::memory_order_relaxed);
    const std::uint64_t ready = released_.load(std::memory_order_acquire) - done;
    if (ready == 0) {
      // Nothing released: wait a little, as a link waits for its tool.
      const timespec ts{0, std::min<long>(max_wait_ms, 1) * 1'000'000L};
      ::nanosleep(&ts, nullptr);
      return 0;
    }
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(ready, out.size()));
    for (std::size_t i = 0; i < n; ++i) {
      drivers::RawFrame& f = out[i];
      f = drivers::RawFrame{};
      f.seq = done + i + 1;
      f.mono_ns = static_cast<std::int64_t>(f.seq) * 1'000'000;
      f.utc_ns = 1'700'000'000'000'000'000 + f.mono_ns;
      if (valid_) {
        f.g = {0, 0, 1000};
        f.h = {200, 100, 400};
      }
    }
    delivered_.store(done + n, std::memory_order_release);
    return n;
  }
  void close() noexcept override { state_ = drivers::LinkState::closed; }
  drivers::LinkState state() const noexcept override { return state_; }
  drivers::LinkCounters counters() const noexcept override {
    drivers::LinkCounters c;
    c.frames = delivered_.load(std::memory_order_relaxed);
    return c;
  }
  std::string describe() const override { return "scripted"; }
  std::string last_error() const override { return {}; }

 private:
  const bool valid_;
  std::atomic<std::uint64_t> released_{0}, delivered_{0};
  std::atomic<drivers::LinkState> state_{drivers::LinkState::closed};
};

}  // namespace mwd::test
