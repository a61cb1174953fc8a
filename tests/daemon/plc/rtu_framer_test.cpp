#include "daemon/plc/rtu_framer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mwd::daemon::plc {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr std::int64_t kSilence = 5'000'000;

Bytes with_crc(Bytes b) {
  const std::uint16_t crc = crc16(b);
  b.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  b.push_back(static_cast<std::uint8_t>(crc >> 8));
  return b;
}

struct Seen {
  std::vector<Bytes> frames;
  int bad_crc = 0, too_long = 0;
};
void push_all(RtuFramer& f, const Bytes& b, std::int64_t t, Seen& seen) {
  std::span<const std::uint8_t> in(b);
  while (!in.empty()) {
    const auto r = f.push(in, t);
    in = in.subspan(r.consumed);
    if (r.event == RtuEvent::frame) seen.frames.emplace_back(f.frame().begin(), f.frame().end());
    if (r.event == RtuEvent::bad_crc) ++seen.bad_crc;
    if (r.event == RtuEvent::too_long) ++seen.too_long;
  }
}

TEST(PlcRtuFramer, KnownCrc) {
  EXPECT_EQ(with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x0A}), (Bytes{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A, 0xC5, 0xCD}));
}

TEST(PlcRtuFramer, FramesInPiecesAndBackToBack) {
  const Bytes read = with_crc({0x01, 0x04, 0x00, 0x0A, 0x00, 0x02});
  RtuFramer f(kSilence);
  Seen seen;
  for (std::size_t i = 0; i < read.size(); ++i) push_all(f, {read[i]}, 1'000'000 + static_cast<std::int64_t>(i), seen);
  Bytes two = read;
  two.insert(two.end(), read.begin(), read.end());
  push_all(f, two, 2'000'000, seen);
  ASSERT_EQ(seen.frames.size(), 3u);
  EXPECT_EQ(seen.frames[2], read);
}

TEST(PlcRtuFramer, LengthFromTheFunctionCode) {
  const Bytes write_multiple = with_crc({0x01, 0x10, 0x00, 0x00, 0x00, 0x02, 0x04, 1, 2, 3, 4});
  const Bytes unknown = with_crc({0x01, 0x41, 0x99});
  RtuFramer f(kSilence);
  Seen seen;
  push_all(f, write_multiple, 1'000'000, seen);
  push_all(f, unknown, 2'000'000, seen);
  ASSERT_EQ(seen.frames.size(), 2u);
  EXPECT_EQ(seen.frames[0], write_multiple);
  EXPECT_EQ(seen.frames[1], unknown);
}

TEST(PlcRtuFramer, BadCrcResynchronisesWithoutWaitingForSilence) {
  Bytes corrupt = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x0A});
  corrupt[7] ^= 0x55;
  const Bytes good = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x01});
  RtuFramer f(kSilence);
  Seen seen;
  push_all(f, corrupt, 1'000'000, seen);
  EXPECT_EQ(seen.bad_crc, 1);
  push_all(f, good, 1'000'000 + kSilence / 2, seen);  // no gap: found by the resynchronising scan
  ASSERT_EQ(seen.frames.size(), 1u);
  EXPECT_EQ(seen.frames[0], good);
  EXPECT_TRUE(f.frame_is_request());
  push_all(f, good, 1'000'000 + 3 * kSilence, seen);  // and after a silence
  ASSERT_EQ(seen.frames.size(), 2u);
  EXPECT_EQ(seen.frames[1], good);
}

// A bus: the master asks slave 5, slave 5 replies, the master asks us, with
// no silence the loop could see between them (3.5 characters at 19200 baud
// is 2 ms, less than the 5 ms the slave waits for).
TEST(PlcRtuFramer, OtherSlavesRepliesAreSteppedOver) {
  const Bytes ask5 = with_crc({0x05, 0x03, 0x00, 0x10, 0x00, 0x02});
  const Bytes reply5 = with_crc({0x05, 0x03, 0x04, 0x12, 0x34, 0x56, 0x78});
  const Bytes exc5 = with_crc({0x05, 0x83, 0x02});
  const Bytes write5 = with_crc({0x05, 0x10, 0x00, 0x00, 0x00, 0x02, 0x04, 1, 2, 3, 4});
  const Bytes write5_reply = with_crc({0x05, 0x10, 0x00, 0x00, 0x00, 0x02});
  const Bytes ask_us = with_crc({0x11, 0x03, 0x00, 0x00, 0x00, 0x0A});
  Bytes bus;
  for (const Bytes* b : {&ask5, &reply5, &ask_us, &ask5, &exc5, &write5, &write5_reply, &ask_us})
    bus.insert(bus.end(), b->begin(), b->end());
  RtuFramer f(kSilence);
  Seen seen;
  std::vector<bool> request;
  std::span<const std::uint8_t> in(bus);
  while (!in.empty()) {
    const auto r = f.push(in, 1'000'000);
    in = in.subspan(r.consumed);
    if (r.event == RtuEvent::frame) {
      seen.frames.emplace_back(f.frame().begin(), f.frame().end());
      request.push_back(f.frame_is_request());
    }
    if (r.event == RtuEvent::bad_crc) ++seen.bad_crc;
  }
  EXPECT_EQ(seen.bad_crc, 0);
  ASSERT_EQ(seen.frames.size(), 8u);
  EXPECT_EQ(seen.frames[1], reply5);
  EXPECT_FALSE(request[1]) << "a reply, never answered";
  EXPECT_EQ(seen.frames[2], ask_us);
  EXPECT_TRUE(request[2]);
  EXPECT_FALSE(request[4]) << "an exception reply";
  EXPECT_TRUE(request[5]);
  EXPECT_FALSE(request[6]) << "an FC16 reply";
  EXPECT_EQ(seen.frames[7], ask_us);
  EXPECT_TRUE(request[7]);
}

// Garbage, then a request with no silence between (a master flooding the
// line): the request is found at its last byte or, when a longer candidate
// swallowed it, as soon as the line falls silent after it.
TEST(PlcRtuFramer, ARequestGluedToGarbageIsFound) {
  const Bytes ask_us = with_crc({0x11, 0x04, 0x00, 0x64, 0x00, 0x02});
  for (std::uint32_t seed = 1; seed <= 200; ++seed) {
    Bytes stream;
    std::uint32_t x = seed;
    const std::size_t n = 20 + seed % 200;
    for (std::size_t i = 0; i < n; ++i) {
      x = x * 1103515245u + 12345u;
      stream.push_back(static_cast<std::uint8_t>(x >> 16));
    }
    stream.insert(stream.end(), ask_us.begin(), ask_us.end());
    RtuFramer f(kSilence);
    Seen seen;
    push_all(f, stream, 1'000'000, seen);
    if (seen.frames.empty() || seen.frames.back() != ask_us) {  // swallowed by a longer candidate:
      ASSERT_TRUE(f.buffered()) << "seed " << seed;             // found when the line falls silent
      ASSERT_EQ(f.at_silence(), RtuEvent::frame) << "seed " << seed;
      seen.frames.emplace_back(f.frame().begin(), f.frame().end());
      EXPECT_TRUE(f.frame_is_request());
    }
    ASSERT_FALSE(seen.frames.empty()) << "seed " << seed;
    EXPECT_EQ(seen.frames.back(), ask_us) << "seed " << seed;
  }
}

TEST(PlcRtuFramer, APartialFrameIsDroppedAtTheNextSilence) {
  const Bytes good = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x01});
  RtuFramer f(kSilence);
  Seen seen;
  push_all(f, Bytes(good.begin(), good.begin() + 5), 1'000'000, seen);
  push_all(f, good, 1'000'000 + 2 * kSilence, seen);
  ASSERT_EQ(seen.frames.size(), 1u);
  EXPECT_EQ(f.discarded_bytes(), 5u);
}

TEST(PlcRtuFramer, NoiseIsBounded) {
  Bytes noise(600, 0x00);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i * 37 + 1) | 0x40;
  noise[1] = 0x42;  // unknown function: CRC search
  RtuFramer f(kSilence);
  Seen seen;
  push_all(f, noise, 1'000'000, seen);
  EXPECT_LE(seen.frames.size(), 1u);
  EXPECT_GE(seen.too_long + seen.bad_crc + static_cast<int>(seen.frames.size()), 1);
  const Bytes good = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x01});
  seen.frames.clear();
  push_all(f, good, 1'000'000 + 2 * kSilence, seen);
  ASSERT_EQ(seen.frames.size(), 1u);
}

}  // namespace
}  // namespace mwd::daemon::plc
