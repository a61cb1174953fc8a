// The station survey's record: what an empty one says, and the names its
// enums are written with (the survey log and the display use them).
#include "core/station_survey.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mwd {
namespace {

TEST(StationSurvey, AnEmptySurveyClaimsNothing) {
  const StationSurvey s;
  EXPECT_EQ(s.id, 0u);
  EXPECT_EQ(s.frames, 0u);
  EXPECT_TRUE(std::isnan(s.md_m)) << "no depth given";
  EXPECT_TRUE(std::isnan(s.azimuth_vector_deg)) << "no vector model";
  EXPECT_FALSE(s.azimuth_defined);
  EXPECT_EQ(s.model, CorrectionModel::none);
  EXPECT_EQ(s.fit_id, 0u);
  EXPECT_EQ(s.trigger, SurveyTrigger::still);
  EXPECT_TRUE(s.qc.pass()) << "nothing checked is nothing failed";
}

TEST(StationSurvey, QcPassesOnlyWhenEveryCheckMadePasses) {
  SurveyQc qc;
  qc.gravity.checked = true;
  qc.gravity.pass = true;
  EXPECT_TRUE(qc.pass());
  qc.dip.checked = true;
  qc.dip.pass = false;
  EXPECT_FALSE(qc.pass());
  qc.dip.checked = false;  // a check not made does not count
  EXPECT_TRUE(qc.pass());
}

TEST(StationSurvey, NamesOfModelsAndTriggers) {
  EXPECT_STREQ(to_string(CorrectionModel::none), "none");
  EXPECT_STREQ(to_string(CorrectionModel::polynomial), "polynomial");
  EXPECT_STREQ(to_string(CorrectionModel::vector), "vector");
  EXPECT_STREQ(to_string(CorrectionModel::vector_polynomial), "vector+polynomial");
  EXPECT_STREQ(to_string(SurveyTrigger::still), "still");
  EXPECT_STREQ(to_string(SurveyTrigger::command), "command");
}

}  // namespace
}  // namespace mwd
