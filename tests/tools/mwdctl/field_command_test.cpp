// mwdctl field's argument helpers: dates and UTM zones.
#include "tools/mwdctl/field_command.hpp"

#include <gtest/gtest.h>

namespace {

using mwd::tools::parse_field_date;
using mwd::tools::parse_utm_zone;

TEST(FieldCommand, DecimalYearsPassThrough) {
  EXPECT_DOUBLE_EQ(parse_field_date("2026.5"), 2026.5);
  EXPECT_DOUBLE_EQ(parse_field_date("2027"), 2027.0);
}

TEST(FieldCommand, CalendarDatesCountDaysAsTheWmmSoftwareDoes) {
  EXPECT_DOUBLE_EQ(parse_field_date("2025-01-01"), 2025.0);
  EXPECT_DOUBLE_EQ(parse_field_date("2026-07-02"), 2026.0 + 182.0 / 365.0);
  EXPECT_DOUBLE_EQ(parse_field_date("2028-12-31"), 2028.0 + 365.0 / 366.0);  // leap year
}

TEST(FieldCommand, RefusesBadDates) {
  for (const char* bad : {"", "2026.5x", "2026-02-30", "2026-13-01", "26-01-01", "2026/01/01", "1850", "nan"})
    EXPECT_THROW(parse_field_date(bad), mwd::tools::FieldDateError) << bad;
}

TEST(FieldCommand, UtmZones) {
  EXPECT_EQ(parse_utm_zone("31", 57.0).number, 31);
  EXPECT_EQ(parse_utm_zone("31", 57.0).hemisphere, mwd::geo::Hemisphere::north);
  EXPECT_EQ(parse_utm_zone("23", -22.0).hemisphere, mwd::geo::Hemisphere::south);
  EXPECT_EQ(parse_utm_zone("23S", 5.0).hemisphere, mwd::geo::Hemisphere::south);
  EXPECT_EQ(parse_utm_zone("6n", -5.0).hemisphere, mwd::geo::Hemisphere::north);
  for (const char* bad : {"", "0", "61", "N", "31X", "3 1", "-5"})
    EXPECT_THROW(parse_utm_zone(bad, 0.0), std::invalid_argument) << bad;
}

}  // namespace
