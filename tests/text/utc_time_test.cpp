// The UTC formatter: every form, floored, over the whole int64 range.
#include "text/utc_time.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace mwd::text {
namespace {

constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();

TEST(UtcTime, IsoWithMilliseconds) {
  EXPECT_EQ(utc_time_text(0, UtcForm::iso_milli), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(utc_time_text(-1, UtcForm::iso_milli), "1969-12-31T23:59:59.999Z");
  EXPECT_EQ(utc_time_text(951'782'400'999'999'999, UtcForm::iso_milli), "2000-02-29T00:00:00.999Z");
  EXPECT_EQ(utc_time_text(1'782'971'200'123'456'789, UtcForm::iso_milli), "2026-07-02T05:46:40.123Z");
  EXPECT_EQ(utc_time_text(kMax, UtcForm::iso_milli), "2262-04-11T23:47:16.854Z");
  EXPECT_EQ(utc_time_text(kMin, UtcForm::iso_milli), "1677-09-21T00:12:43.145Z");
}

TEST(UtcTime, IsoWithMicroseconds) {
  char buf[kUtcTextMax];
  EXPECT_EQ(format_utc_time(1'765'000'000'123'456'789, UtcForm::iso_micro, buf), 27u);
  EXPECT_STREQ(buf, "2025-12-06T05:46:40.123456Z");
  format_utc_time(-1'000, UtcForm::iso_micro, buf);  // just before the epoch
  EXPECT_STREQ(buf, "1969-12-31T23:59:59.999999Z");
  format_utc_time(-1, UtcForm::iso_micro, buf);
  EXPECT_STREQ(buf, "1969-12-31T23:59:59.999999Z");
  EXPECT_EQ(utc_time_text(kMax, UtcForm::iso_micro), "2262-04-11T23:47:16.854775Z");
}

TEST(UtcTime, SecondsForPeopleAndForFileNames) {
  EXPECT_EQ(utc_time_text(1'765'000'000'999'999'999, UtcForm::spaced_seconds), "2025-12-06 05:46:40Z");
  EXPECT_EQ(utc_time_text(1'765'000'000'999'999'999, UtcForm::compact_seconds), "20251206T054640Z");
  EXPECT_EQ(utc_time_text(kMin, UtcForm::compact_seconds), "16770921T001243Z");
}

}  // namespace
}  // namespace mwd::text
