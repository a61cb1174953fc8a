#include "drivers/can/sample_pairer.hpp"

#include <gtest/gtest.h>

namespace mwd::drivers::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;
const std::array<std::int16_t, 3> kG{1, 2, 3};
const std::array<std::int16_t, 3> kH{-4, -5, -6};

TEST(SamplePairer, PairsHalvesWithTheSameCounterInEitherOrder) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  EXPECT_FALSE(p.offer(Half::field, kH, 7, {10 * kMs, 99}, f).complete);
  EXPECT_EQ(p.pending(), 1u);
  const OfferResult r = p.offer(Half::gravity, kG, 7, {12 * kMs, 100}, f);
  ASSERT_TRUE(r.complete);
  EXPECT_EQ(r.dropped, 0u);
  EXPECT_EQ(f.g, kG);
  EXPECT_EQ(f.h, kH);
  EXPECT_EQ(f.counter, 7);
  EXPECT_EQ(f.mono_ns, 10 * kMs);  // the earlier half's time
  EXPECT_EQ(f.utc_ns, 99);
  EXPECT_EQ(p.pending(), 0u);
}

// With the temperature channel the pair joins the halves' bytes: gravity's
// is the low byte, field's the high, whichever comes first.
TEST(SamplePairer, JoinsTheTemperatureBytesOfBothHalves) {
  SamplePairer p(50 * kMs, true);
  RawFrame f;
  EXPECT_FALSE(p.offer(Half::field, kH, 7, 0xFB, {10 * kMs, 0}, f).complete);
  ASSERT_TRUE(p.offer(Half::gravity, kG, 7, 0x2E, {11 * kMs, 0}, f).complete);
  EXPECT_EQ(f.temperature, -1234);
  EXPECT_FALSE(p.offer(Half::gravity, kG, 8, 0x00, {20 * kMs, 0}, f).complete);
  ASSERT_TRUE(p.offer(Half::field, kH, 8, 0x80, {21 * kMs, 0}, f).complete);
  EXPECT_EQ(f.temperature, kNoTemperature) << "0x8000: no reading";
  SamplePairer off(50 * kMs);
  off.offer(Half::gravity, kG, 1, 0x15, {0, 0}, f);
  ASSERT_TRUE(off.offer(Half::field, kH, 1, 0x22, {1, 0}, f).complete);
  EXPECT_EQ(f.temperature, kNoTemperature) << "without the channel the bytes mean nothing";
}

TEST(SamplePairer, DifferentCountersDoNotPair) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  EXPECT_FALSE(p.offer(Half::gravity, kG, 1, {0, 0}, f).complete);
  EXPECT_FALSE(p.offer(Half::field, kH, 2, {1, 0}, f).complete);
  EXPECT_EQ(p.pending(), 2u);
}

TEST(SamplePairer, HalfWithoutPartnerExpiresAfterTimeout) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  p.offer(Half::gravity, kG, 3, {100 * kMs, 0}, f);
  EXPECT_EQ(p.next_deadline(), 150 * kMs);
  EXPECT_EQ(p.expire(150 * kMs), 0u);  // exactly at the timeout: still waiting
  EXPECT_EQ(p.expire(151 * kMs), 1u);
  EXPECT_EQ(p.pending(), 0u);
  // A late partner now starts a new pending half instead of pairing.
  EXPECT_FALSE(p.offer(Half::field, kH, 3, {152 * kMs, 0}, f).complete);
}

TEST(SamplePairer, StalePartnerIsDroppedNotPaired) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  p.offer(Half::gravity, kG, 3, {0, 0}, f);
  const OfferResult r = p.offer(Half::field, kH, 3, {60 * kMs, 0}, f);  // never expired explicitly
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.dropped, 1u);
  EXPECT_EQ(p.pending(), 1u);
}

TEST(SamplePairer, SameHalfTwiceDropsTheOlder) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  p.offer(Half::gravity, kG, 3, {0, 0}, f);
  const OfferResult r = p.offer(Half::gravity, {9, 9, 9}, 3, {1 * kMs, 0}, f);
  EXPECT_EQ(r.dropped, 1u);
  ASSERT_TRUE(p.offer(Half::field, kH, 3, {2 * kMs, 0}, f).complete);
  EXPECT_EQ(f.g, (std::array<std::int16_t, 3>{9, 9, 9}));
}

TEST(SamplePairer, CounterWrapsThrough256) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  int complete = 0;
  for (int i = 0; i < 600; ++i) {
    const auto c = static_cast<std::uint8_t>(i);
    const std::int64_t t = i * kMs;
    p.offer(Half::gravity, kG, c, {t, 0}, f);
    if (p.offer(Half::field, kH, c, {t, 0}, f).complete) ++complete;
  }
  EXPECT_EQ(complete, 600);
  EXPECT_EQ(p.pending(), 0u);
}

TEST(SamplePairer, ClearForgetsPending) {
  SamplePairer p(50 * kMs);
  RawFrame f;
  p.offer(Half::gravity, kG, 1, {0, 0}, f);
  p.clear();
  EXPECT_EQ(p.pending(), 0u);
  EXPECT_EQ(p.next_deadline(), std::numeric_limits<std::int64_t>::max());
}

}  // namespace
}  // namespace mwd::drivers::can
