#include "daemon/wits/wits_record.hpp"

#include <gtest/gtest.h>

namespace mwd::daemon {
namespace {

Snapshot survey() {
  Snapshot s;
  s.frames = 10;
  s.valid = true;
  s.azimuth_defined = true;
  s.inclination_deg = 90.0;
  s.azimuth_raw_deg = 17.954;
  s.azimuth_true_deg = 37.506;
  s.azimuth_grid_deg = 38.756;
  s.magnetic_toolface_deg = 211.4;
  s.gravity_toolface_deg = 181.3;
  return s;
}

TEST(WitsRecord, Record07WithTheFiveSurveyItems) {
  const auto r = wits_survey_record(survey(), {});
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, "&&\r\n071390.00\r\n071417.95\r\n071537.51\r\n0716211.40\r\n0717181.30\r\n!!\r\n");
}

TEST(WitsRecord, GridNorthAndDepth) {
  WitsRecordOptions o;
  o.north = WitsNorth::grid_north;
  o.decimals = 1;
  const auto r = wits_survey_record(survey(), o, 1234.5);
  ASSERT_TRUE(r);
  EXPECT_EQ(*r, "&&\r\n07081234.5\r\n071390.0\r\n071418.0\r\n071538.8\r\n0716211.4\r\n0717181.3\r\n!!\r\n");
}

TEST(WitsRecord, NoAzimuthItemsNearVerticalAndNothingWithoutASurvey) {
  Snapshot s = survey();
  s.azimuth_defined = false;
  const auto r = wits_survey_record(s, {});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->find("0714"), std::string::npos);
  EXPECT_EQ(r->find("0715"), std::string::npos);
  s.valid = false;
  EXPECT_FALSE(wits_survey_record(s, {}));
  EXPECT_FALSE(wits_survey_record(Snapshot{}, {}));
}

}  // namespace
}  // namespace mwd::daemon
