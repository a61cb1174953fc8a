// The cost floor of the daemon's 100 Hz design on this machine: one thread
// sleeping to the next poll and waking a second through an eventfd, as the
// acquisition and processing threads do for every frame. Prints CPU % of
// one core at 100 Hz. On a paravirtualised VM each wake-up is expensive;
// compare the daemon's own figure with this one.
#include <poll.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <thread>

int main() {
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
  constexpr int kCycles = 1000;
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  for (int i = 0; i < kCycles; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::uint64_t one = 1;
    if (::write(efd, &one, sizeof one) < 0) break;
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  stop = true;
  const std::uint64_t one = 1;
  if (::write(efd, &one, sizeof one) < 0) return 1;
  consumer.join();
  const double cpu_s = static_cast<double>(c1.tv_sec - c0.tv_sec) + static_cast<double>(c1.tv_nsec - c0.tv_nsec) * 1e-9;
  std::printf("wake-up floor: sleep to the next 100 Hz tick + eventfd wake of a second thread: "
              "CPU %.2f %% of one core (%.1f us per cycle)\n",
              cpu_s / (kCycles * 0.01) * 100.0, cpu_s / kCycles * 1e6);
  return 0;
}
