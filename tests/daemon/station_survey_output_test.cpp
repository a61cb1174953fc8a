// A station survey on its way out of the daemon: the STATION line (the
// acknowledgement), the WITS record 07 with its 0708 depth, the journal line.
#include "daemon/station_survey_output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/sensor_model.hpp"
#include "daemon/wits/wits_record.hpp"

namespace mwd::daemon {
namespace {

StationSurvey sample() {
  const SensorReadings r = ideal_readings({45.0, 120.0, 30.0}, {50000.0, 60.0});
  StationSurvey s;
  s.id = 12;
  s.utc_ns = 1'765'000'000'000'000'000;
  s.trigger = SurveyTrigger::command;
  s.md_m = 1234.5;
  s.frames = 20;
  s.g = r.g;
  s.h = r.h;
  const Survey v = compute_survey(r.g, r.h);
  s.inclination_deg = v.inclination_deg;
  s.azimuth_defined = true;
  s.azimuth_raw_deg = v.azimuth_deg;
  s.azimuth_vector_deg = v.azimuth_deg;
  s.azimuth_compensated_deg = v.azimuth_deg;
  s.azimuth_true_deg = v.azimuth_deg + 2.0;
  s.azimuth_grid_deg = v.azimuth_deg + 1.5;
  s.toolface_deg = v.toolface_deg;
  s.total_gravity = v.total_gravity;
  s.total_field = v.total_field;
  s.dip_deg = v.dip_deg;
  s.qc.field.checked = true;
  s.qc.field.pass = false;
  s.qc.field.value = 50412.0;
  s.qc.field.reference = 50000.0;
  s.qc.field.limit = 300.0;
  s.model = CorrectionModel::vector;
  return s;
}

TEST(StationSurveyOutput, StationLineCarriesTheLoggedRecord) {
  const std::string line = format_station_line(sample(), true, "");
  ASSERT_EQ(line.back(), '\n');
  ASSERT_EQ(line.find('\n'), line.size() - 1);
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["class"], "STATION");
  EXPECT_EQ(j["logged"], true);
  EXPECT_FALSE(j.contains("error"));
  EXPECT_EQ(j["survey"]["id"], 12);
  EXPECT_EQ(j["survey"]["trigger"], "command");
  EXPECT_DOUBLE_EQ(j["survey"]["md_m"].get<double>(), 1234.5);
  EXPECT_EQ(j["survey"]["model"], "vector");
  EXPECT_EQ(j["survey"]["qc"]["pass"], false);

  // Not logged: the reason travels with it, quotes escaped, and the line stays JSON.
  const auto k = nlohmann::json::parse(format_station_line(sample(), false, "disk \"full\"\\"));
  EXPECT_EQ(k["logged"], false);
  EXPECT_EQ(k["error"], "disk \"full\"\\");
}

TEST(StationSurveyOutput, WitsRecordHasTheDepthAndTheSurveysAngles) {
  const StationSurvey s = sample();
  const auto rec = wits_survey_record(station_survey_snapshot(s), {}, s.md_m);
  ASSERT_TRUE(rec);
  EXPECT_NE(rec->find("\r\n07081234.50\r\n"), std::string::npos) << *rec;
  char inc[32];
  std::snprintf(inc, sizeof inc, "\r\n0713%.2f\r\n", s.inclination_deg);
  EXPECT_NE(rec->find(inc), std::string::npos) << *rec;
  char azi[32];
  std::snprintf(azi, sizeof azi, "\r\n0715%.2f\r\n", s.azimuth_true_deg);
  EXPECT_NE(rec->find(azi), std::string::npos) << *rec;
  // Both toolfaces come from the averaged frame.
  EXPECT_NE(rec->find("\r\n07173"), std::string::npos) << *rec;  // gravity toolface 30 deg
}

TEST(StationSurveyOutput, JournalSummarySaysWhatFailed) {
  const std::string t = station_survey_summary(sample());
  EXPECT_NE(t.find("survey 12 (command, MD 1234.50 m)"), std::string::npos) << t;
  EXPECT_NE(t.find("QC FAILED: B +412 nT"), std::string::npos) << t;
  StationSurvey v = sample();
  v.azimuth_defined = false;
  v.md_m = std::numeric_limits<double>::quiet_NaN();
  v.qc = SurveyQc{};
  const std::string u = station_survey_summary(v);
  EXPECT_NE(u.find("azimuth undefined"), std::string::npos) << u;
  EXPECT_NE(u.find("QC ok"), std::string::npos) << u;
  EXPECT_EQ(u.find("MD"), std::string::npos) << u;
}

}  // namespace
}  // namespace mwd::daemon
