#include "daemon/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace mwd::daemon {
namespace {

TEST(SpscRing, FullRingRefusesInsteadOfBlocking) {
  SpscRing<int> r(4);
  EXPECT_EQ(r.capacity(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_FALSE(r.push(99));
  EXPECT_EQ(*r.begin_read(), 0);
  r.commit_read();
  EXPECT_TRUE(r.push(4));
  EXPECT_THROW(SpscRing<int>(1), std::invalid_argument);
  EXPECT_EQ(SpscRing<int>(5).capacity(), 8u);
}

TEST(SpscRing, TwoThreadsSeeEveryValueInOrder) {
  SpscRing<std::uint64_t> r(64);
  constexpr std::uint64_t kN = 2'000'000;
  std::uint64_t drops = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN; ++i)
      while (!r.push(i)) ++drops;  // the test retries; the daemon counts a drop
  });
  std::uint64_t expect = 0;
  while (expect < kN) {
    if (const std::uint64_t* v = r.begin_read()) {
      ASSERT_EQ(*v, expect);
      r.commit_read();
      ++expect;
    }
  }
  producer.join();
  EXPECT_EQ(expect, kN);
}

}  // namespace
}  // namespace mwd::daemon
