#include "daemon/base/snapshot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace mwd::daemon {
namespace {

// A reader never sees fields from two different publishes.
TEST(SnapshotCell, ReadersNeverSeeATornSnapshot) {
  SnapshotCell cell;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    Snapshot s;
    for (std::uint64_t i = 1; !stop; ++i) {
      s.seq = i;
      s.frames = i;
      s.inclination_deg = static_cast<double>(i);
      s.azimuth_deg = static_cast<double>(i) * 2.0;
      s.sectors = static_cast<int>(i % 1000);
      cell.publish(s);
    }
  });
  std::uint64_t last = 0, torn = 0, reads = 0;
  for (int k = 0; k < 200000; ++k) {
    const Snapshot s = cell.read();
    ++reads;
    if (s.seq == 0) continue;
    torn += s.frames != s.seq || s.inclination_deg != static_cast<double>(s.seq) ||
            s.azimuth_deg != 2.0 * static_cast<double>(s.seq) || s.sectors != static_cast<int>(s.seq % 1000);
    EXPECT_GE(s.seq, last);
    last = s.seq;
  }
  stop = true;
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_GT(last, 0u);
}

}  // namespace
}  // namespace mwd::daemon
