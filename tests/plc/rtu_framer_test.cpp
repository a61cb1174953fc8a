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
  EXPECT_EQ(with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x0A}),
            (Bytes{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A, 0xC5, 0xCD}));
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

TEST(PlcRtuFramer, BadCrcResynchronisesAfterSilence) {
  Bytes corrupt = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x0A});
  corrupt[7] ^= 0x55;
  const Bytes good = with_crc({0x01, 0x03, 0x00, 0x00, 0x00, 0x01});
  RtuFramer f(kSilence);
  Seen seen;
  push_all(f, corrupt, 1'000'000, seen);
  push_all(f, good, 1'000'000 + kSilence / 2, seen);  // no gap: still discarding
  EXPECT_EQ(seen.bad_crc, 1);
  EXPECT_TRUE(seen.frames.empty());
  push_all(f, good, 1'000'000 + 3 * kSilence, seen);  // after a silence
  ASSERT_EQ(seen.frames.size(), 1u);
  EXPECT_EQ(seen.frames[0], good);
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
