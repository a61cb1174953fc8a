// What the pipeline's thread hand-offs cost, by mechanism, at the rates that
// matter (frames at 100 Hz and 1 kHz), printed as figures:
//   - a producer sleeping to each tick hands one item to a sleeping consumer
//     through an SPSC ring and wakes it: (a) the pipeline's flag + futex
//     handshake, (b) a mutex + condition variable. CPU per hand-off (the
//     whole process, both threads) and the wake latency (p50 / p99);
//   - the same producer when the consumer is awake (no sleep, no system
//     call): ns per hand-off of each mechanism's check;
//   - the latest-frame snapshot: (a) the seqlock (daemon/base/snapshot.hpp),
//     (b) a mutex around a copy: ns per publish and per read, and the
//     longest a publish waited while a reader hammered the cell.
// The machine is shared: run it a few times.
#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "daemon/base/snapshot.hpp"
#include "daemon/spsc_ring.hpp"

namespace {

std::int64_t now_ns(clockid_t clock = CLOCK_MONOTONIC) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until(std::int64_t t) {
  const timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

// (a) As the pipeline wakes its processing thread.
class FutexHandshake {
 public:
  void wake() noexcept {
    if (sleeping_.exchange(0, std::memory_order_acq_rel) == 1)
      ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&sleeping_), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }
  template <class Ready>
  void sleep(Ready ready, std::int64_t timeout_ns) noexcept {
    sleeping_.exchange(1, std::memory_order_acq_rel);
    if (!ready()) {
      const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
      ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&sleeping_), FUTEX_WAIT_PRIVATE, 1, &ts, nullptr, 0);
    }
    sleeping_.exchange(0, std::memory_order_acq_rel);
  }

 private:
  std::atomic<std::uint32_t> sleeping_{0};
};

// (b) The textbook way: the flag under a mutex, a condition variable to wait on.
class CondvarHandshake {
 public:
  void wake() noexcept {
    bool was_sleeping = false;
    {
      std::lock_guard lock(mutex_);
      was_sleeping = sleeping_;
      sleeping_ = false;
    }
    if (was_sleeping) cv_.notify_one();  // outside the lock: the woken thread does not block on it
  }
  template <class Ready>
  void sleep(Ready ready, std::int64_t timeout_ns) noexcept {
    std::unique_lock lock(mutex_);
    sleeping_ = true;
    cv_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), [&] { return !sleeping_ || ready(); });
    sleeping_ = false;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool sleeping_ = false;
};

struct Handoff {
  double cpu_us = 0;  // process CPU per hand-off
  double p50_us = 0, p99_us = 0;
};

template <class Handshake>
Handoff periodic(double rate_hz, int cycles) {
  Handshake h;
  mwd::daemon::SpscRing<std::int64_t> ring(64);
  std::atomic<bool> stop{false};
  std::vector<std::int64_t> latency;
  latency.reserve(static_cast<std::size_t>(cycles));
  std::thread consumer([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      while (const std::int64_t* t = ring.begin_read()) {
        latency.push_back(now_ns() - *t);
        ring.commit_read();
      }
      h.sleep([&] { return ring.size() != 0 || stop.load(std::memory_order_relaxed); }, 100'000'000);
    }
  });
  const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::int64_t c0 = now_ns(CLOCK_PROCESS_CPUTIME_ID);
  std::int64_t next = now_ns();
  for (int i = 0; i < cycles; ++i) {
    next += period;
    sleep_until(next);
    ring.push(now_ns());
    h.wake();
  }
  sleep_until(next + period);  // the last hand-off completes
  const std::int64_t cpu = now_ns(CLOCK_PROCESS_CPUTIME_ID) - c0;
  stop = true;
  h.wake();
  consumer.join();
  std::sort(latency.begin(), latency.end());
  Handoff r;
  r.cpu_us = static_cast<double>(cpu) / cycles / 1e3;
  if (!latency.empty()) {
    r.p50_us = static_cast<double>(latency[latency.size() / 2]) / 1e3;
    r.p99_us = static_cast<double>(latency[latency.size() * 99 / 100]) / 1e3;
  }
  return r;
}

// The producer's cost when the consumer is awake: its wake() finds nobody asleep.
template <class Handshake>
double awake_ns(int n) {
  Handshake h;
  const std::int64_t t0 = now_ns();
  for (int i = 0; i < n; ++i) h.wake();
  return static_cast<double>(now_ns() - t0) / n;
}

class MutexCell {
 public:
  void publish(const mwd::daemon::Snapshot& s) noexcept {
    std::lock_guard lock(mutex_);
    value_ = s;
  }
  mwd::daemon::Snapshot read() const noexcept {
    std::lock_guard lock(mutex_);
    return value_;
  }

 private:
  mutable std::mutex mutex_;
  mwd::daemon::Snapshot value_;
};

struct CellFigures {
  double publish_ns = 0, read_ns = 0, worst_publish_us = 0;
};

template <class Cell>
CellFigures cell_figures() {
  Cell cell;
  mwd::daemon::Snapshot s;
  CellFigures f;
  constexpr int kN = 1'000'000;
  std::int64_t t0 = now_ns();
  for (int i = 0; i < kN; ++i) {
    s.seq = static_cast<std::uint64_t>(i);
    cell.publish(s);
  }
  f.publish_ns = static_cast<double>(now_ns() - t0) / kN;
  t0 = now_ns();
  std::uint64_t sum = 0;
  for (int i = 0; i < kN; ++i) sum += cell.read().seq;
  f.read_ns = static_cast<double>(now_ns() - t0) / kN;
  // A reader reading without pause (a busy PLC poll loop) while the writer
  // publishes at 1 kHz: the longest single publish.
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop.load(std::memory_order_relaxed)) sum += cell.read().seq;
  });
  std::int64_t worst = 0, next = now_ns();
  for (int i = 0; i < 2000; ++i) {
    next += 1'000'000;
    sleep_until(next);
    const std::int64_t a = now_ns();
    s.seq = static_cast<std::uint64_t>(i);
    cell.publish(s);
    worst = std::max(worst, now_ns() - a);
  }
  stop = true;
  reader.join();
  f.worst_publish_us = static_cast<double>(worst) / 1e3;
  if (sum == 42) std::printf(" ");  // keep the reads
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const int seconds = argc > 1 ? std::atoi(argv[1]) : 5;
  std::printf("thread hand-off, a producer sleeping to each tick wakes a sleeping consumer (%d s per figure):\n",
              seconds);
  for (const double rate : {100.0, 1000.0}) {
    const int cycles = static_cast<int>(rate) * seconds;
    const Handoff f = periodic<FutexHandshake>(rate, cycles);
    const Handoff c = periodic<CondvarHandshake>(rate, cycles);
    std::printf(
        "  %4.0f Hz  flag + futex:            CPU %5.1f us per hand-off (%.2f %% of a core), wake p50 %5.1f us, p99 "
        "%6.1f us\n",
        rate, f.cpu_us, f.cpu_us * rate / 1e4, f.p50_us, f.p99_us);
    std::printf(
        "  %4.0f Hz  mutex + condition var.:  CPU %5.1f us per hand-off (%.2f %% of a core), wake p50 %5.1f us, p99 "
        "%6.1f us\n",
        rate, c.cpu_us, c.cpu_us * rate / 1e4, c.p50_us, c.p99_us);
  }
  std::printf("the producer's check when the consumer is awake: flag + futex %.1f ns, mutex + condition var. %.1f ns\n",
              awake_ns<FutexHandshake>(10'000'000), awake_ns<CondvarHandshake>(10'000'000));
  const CellFigures seq = cell_figures<mwd::daemon::SnapshotCell>();
  const CellFigures mtx = cell_figures<MutexCell>();
  std::printf("latest-frame snapshot (%zu bytes):\n", sizeof(mwd::daemon::Snapshot));
  std::printf("  seqlock: publish %.0f ns, read %.0f ns; longest publish at 1 kHz under a reading loop %.1f us\n",
              seq.publish_ns, seq.read_ns, seq.worst_publish_us);
  std::printf("  mutex:   publish %.0f ns, read %.0f ns; longest publish at 1 kHz under a reading loop %.1f us\n",
              mtx.publish_ns, mtx.read_ns, mtx.worst_publish_us);
  return 0;
}
