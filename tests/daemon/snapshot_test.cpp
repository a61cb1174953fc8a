#include "daemon/base/snapshot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <thread>

namespace mwd::daemon {
namespace {

// A reader never sees fields from two different publishes. The writer makes
// a fixed number of publishes back to back (far more often than the pipeline
// does) and the reader reads all the while: bounded by the writer's work, so
// that under ThreadSanitizer, where a publish is slow and a reader retries
// often, the test still ends in about a second.
TEST(SnapshotCell, ReadersNeverSeeATornSnapshot) {
  constexpr std::uint64_t kPublishes = 200000;
  SnapshotCell cell;
  std::atomic<bool> done{false}, reading{false};
  std::atomic<std::uint64_t> seen{0};
  std::thread writer([&] {
    while (!reading.load()) std::this_thread::yield();  // overlap the reader as much as the scheduler lets
    Snapshot s;
    // At least kPublishes, and on until the reader has seen 1000 of them
    // change under it (up to 20 times as many, if the scheduler keeps the
    // two apart).
    for (std::uint64_t i = 1; i <= kPublishes || (seen.load(std::memory_order_relaxed) < 1000 && i <= 20 * kPublishes);
         ++i) {
      s.seq = i;
      s.frames = i;
      s.inclination_deg = static_cast<double>(i);
      s.azimuth_deg = static_cast<double>(i) * 2.0;
      s.sectors = static_cast<int>(i % 1000);
      cell.publish(s);
    }
    done = true;
  });
  std::uint64_t last = 0, torn = 0, reads = 0, changes = 0;
  reading = true;
  while (!done.load()) {
    const Snapshot s = cell.read();
    ++reads;
    if (s.seq == 0) continue;
    torn += s.frames != s.seq || s.inclination_deg != static_cast<double>(s.seq) ||
            s.azimuth_deg != 2.0 * static_cast<double>(s.seq) || s.sectors != static_cast<int>(s.seq % 1000);
    EXPECT_GE(s.seq, last);
    if (s.seq != last) seen.store(++changes, std::memory_order_relaxed);
    last = s.seq;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  // How much the two overlapped is the scheduler's business (on a busy
  // machine the reader may see only a few publishes): reported, not asserted.
  std::printf("%llu reads saw %llu different publishes\n", static_cast<unsigned long long>(reads),
              static_cast<unsigned long long>(changes));
  EXPECT_GE(cell.read().seq, kPublishes) << "the last publish is the one read after the writer ends";
}

}  // namespace
}  // namespace mwd::daemon
