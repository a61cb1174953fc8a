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

TEST(UtcTime, ReadsBackWhatItWritesToTheNanosecond) {
  for (const std::int64_t t : {std::int64_t{0}, std::int64_t{-1}, std::int64_t{951'782'400'999'999'999},
                               std::int64_t{1'782'971'200'123'456'789}, kMax}) {
    const std::string milli = utc_time_text(t, UtcForm::iso_milli);
    const std::optional<std::int64_t> back = parse_utc_time(milli);
    ASSERT_TRUE(back) << milli;
    EXPECT_EQ(*back, t - (((t % 1'000'000) + 1'000'000) % 1'000'000)) << milli;  // floored to the millisecond
    EXPECT_EQ(utc_time_text(*back, UtcForm::iso_milli), milli);
  }
  EXPECT_EQ(parse_utc_time("2026-07-02T05:46:40.123456789Z"), 1'782'971'200'123'456'789);
  EXPECT_EQ(parse_utc_time("2026-07-02T05:46:40.1234567899Z"), 1'782'971'200'123'456'789);  // tenth digit dropped
  EXPECT_EQ(parse_utc_time("1677-09-21T00:12:43.145224192Z"), kMin);                        // the ends of the range
  EXPECT_FALSE(parse_utc_time("1677-09-21T00:12:43.145224191Z"));
  EXPECT_EQ(parse_utc_time("2262-04-11T23:47:16.854775807Z"), kMax);
  EXPECT_FALSE(parse_utc_time("2262-04-11T23:47:16.854775808Z"));
}

TEST(UtcTime, ReadsTheRfc3339FormsInUtcOnly) {
  EXPECT_EQ(parse_utc_time("1970-01-01T00:00:00Z"), 0);
  EXPECT_EQ(parse_utc_time("1970-01-01t00:00:00z"), 0);
  EXPECT_EQ(parse_utc_time("1970-01-01T00:00:00+00:00"), 0);
  EXPECT_EQ(parse_utc_time("2000-03-01T00:00:00.5Z"), 951'868'800'500'000'000);
  EXPECT_EQ(parse_utc_time("2016-12-31T23:59:60Z"), parse_utc_time("2017-01-01T00:00:00Z"));  // a leap second
  for (const char* bad :
       {"", "1970-01-01", "1970-01-01T00:00:00", "1970-01-01 00:00:00Z", "1970-01-01T00:00:00.Z",
        "1970-01-01T00:00:00+01:00", "1970-01-01T00:00:00ZZ", "1970-1-01T00:00:00Z", "2023-02-29T00:00:00Z",
        "2026-13-01T00:00:00Z", "2026-01-01T24:00:00Z", "2026-01-01T00:60:00Z", "2026-01-01T00:00:61Z",
        "+970-01-01T00:00:00Z", "1970-01-01T00:00:0xZ"})
    EXPECT_FALSE(parse_utc_time(bad)) << bad;
}

}  // namespace
}  // namespace mwd::text
