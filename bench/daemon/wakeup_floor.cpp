// The cost floor of the daemon's 100 Hz design on this machine, in CPU % of
// one core at 100 Hz:
//   - one thread sleeping to the next tick and nothing else: the least a
//     pipelined Modbus-RTU poll can cost (one wake-up per poll);
//   - the same thread also waking a second one through an eventfd, as the
//     acquisition thread wakes the processing thread for every frame while
//     a display client takes every frame.
// On a paravirtualised VM each wake-up is expensive; compare the daemon's
// own figures with these.
#include <poll.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <thread>

namespace {

constexpr int kCycles = 1000;
constexpr std::int64_t kPeriodNs = 10'000'000;  // 100 Hz

std::int64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Sleeps to each of kCycles ticks, calling after_wake() on each; returns the
// process's CPU seconds meanwhile (all threads).
template <class F>
double ticks(F after_wake) {
  const std::int64_t c0 = now_ns(CLOCK_PROCESS_CPUTIME_ID);
  std::int64_t next = now_ns(CLOCK_MONOTONIC);
  for (int i = 0; i < kCycles; ++i) {
    next += kPeriodNs;
    const timespec ts{static_cast<time_t>(next / 1'000'000'000), static_cast<long>(next % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
    if (!after_wake()) break;
  }
  return static_cast<double>(now_ns(CLOCK_PROCESS_CPUTIME_ID) - c0) * 1e-9;
}

void report(const char* what, double cpu_s) {
  std::printf("%s: CPU %.2f %% of one core (%.1f us per cycle)\n", what,
              cpu_s / (kCycles * static_cast<double>(kPeriodNs) * 1e-9) * 100.0, cpu_s / kCycles * 1e6);
}

}  // namespace

int main() {
  report("wake-up floor: sleep to the next 100 Hz tick", ticks([] { return true; }));

  const int efd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    while (!stop) {
      pollfd p{efd, POLLIN, 0};
      ::poll(&p, 1, 100);
      std::uint64_t v;
      if (::read(efd, &v, sizeof v) < 0) continue;
    }
  });
  const std::uint64_t one = 1;
  const double both = ticks([&] { return ::write(efd, &one, sizeof one) == sizeof one; });
  stop = true;
  if (::write(efd, &one, sizeof one) < 0) return 1;
  consumer.join();
  report("wake-up floor: sleep to the next 100 Hz tick + eventfd wake of a second thread", both);
  return 0;
}
