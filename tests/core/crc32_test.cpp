// CRC-32 (zlib, PNG, Ethernet) against published values, and the two-piece
// form the survey log and fit state use.
#include "core/crc32.hpp"

#include <gtest/gtest.h>

#include <string>

namespace mwd {
namespace {

TEST(Crc32, PublishedValues) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the catalogue's check value
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(crc32("a"), 0xE8B7BE43u);
}

TEST(Crc32, TwoPiecesAsOneAtEverySplit) {
  const std::string text = "{\"id\":42,\"azimuth_deg\":30.125,\"utc\":\"2025-12-17T06:00:00Z\"}\n";
  for (std::size_t cut = 0; cut <= text.size(); ++cut)
    EXPECT_EQ(crc32(std::string_view(text).substr(0, cut), std::string_view(text).substr(cut)), crc32(text)) << cut;
}

TEST(Crc32, EveryFlippedBitChangesIt) {
  const std::string text = "survey 17 md 1234.5";
  const std::uint32_t good = crc32(text);
  for (std::size_t i = 0; i < text.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = text;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      EXPECT_NE(crc32(bad), good) << i << " " << bit;
    }
}

}  // namespace
}  // namespace mwd
