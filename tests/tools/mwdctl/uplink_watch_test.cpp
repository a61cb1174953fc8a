// mwdctl uplink-watch's pure part: messages of mwd-uplink's topics folded
// into one row per rig and well, the rows as text and as JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/uplink_watch_command.hpp"

namespace {

using namespace mwd::tools::uplink_watch;
using nlohmann::json;

// 2026-07-02T14:03:21Z
const double kT0 = *parse_utc("2026-07-02T14:03:21Z");

std::string survey_payload(const std::string& rig, const std::string& well, const std::string& log_id, std::uint64_t id,
                           const char* utc = "2026-07-02T14:03:21.123Z", bool pass = true) {
  return json{{"rig", rig},
              {"well", well},
              {"log_id", log_id},
              {"survey",
               {{"format", "mwdd-survey"},
                {"id", id},
                {"utc", utc},
                {"trigger", "command"},
                {"md_m", 1500.25},
                {"inclination_deg", 45.126},
                {"azimuth_true_deg", 123.454},
                {"qc", {{"pass", pass}}},
                {"model", "polynomial"},
                {"fit_id", 2}}}}
      .dump();
}

constexpr const char* kLog = "0b9a2c6e-3f5d-4a8b-9c1e-2d3f4a5b6c7d";

TEST(UplinkWatchTime, ParsesIsoUtc) {
  EXPECT_DOUBLE_EQ(*parse_utc("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(*parse_utc("2000-03-01T00:00:00Z"), 951868800.0);
  EXPECT_NEAR(*parse_utc("2026-07-02T14:03:21.123456Z"), kT0 + 0.123456, 1e-6);
  EXPECT_DOUBLE_EQ(*parse_utc("2026-07-02T14:03:21+00:00"), kT0);
  EXPECT_FALSE(parse_utc("2026-07-02 14:03:21Z"));
  EXPECT_FALSE(parse_utc("2026-07-02T14:03:21"));
  EXPECT_FALSE(parse_utc("2026-13-02T14:03:21Z"));
  EXPECT_FALSE(parse_utc("2026-07-02T14:03:21.Z"));
  EXPECT_FALSE(parse_utc(""));
}

TEST(UplinkWatchTime, AgeText) {
  EXPECT_EQ(age_text(0.4), "0s");
  EXPECT_EQ(age_text(59.9), "59s");
  EXPECT_EQ(age_text(60), "1m");
  EXPECT_EQ(age_text(3599), "59m");
  EXPECT_EQ(age_text(7200), "2h");
  EXPECT_EQ(age_text(3 * 86400), "3d");
  EXPECT_EQ(age_text(-5), "0s");  // a rig clock a little ahead
  EXPECT_EQ(age_text(std::nan("")), "-");
}

TEST(UplinkWatchFold, OneRowPerRigAndWellWithEveryTopic) {
  Table t;
  const double now = kT0 + 10;
  EXPECT_EQ(t.fold("mwd/v1/rig-a/w1/online", "true", true, now), FoldResult::folded);
  EXPECT_EQ(t.fold("mwd/v1/rig-a/w1/link",
                   R"({"rig":"rig-a","well":"w1","class":"LINK","time":"2026-07-02T14:03:26.000Z","mwdd":"connected",)"
                   R"("tool":"up","log_id":"x","acked_id":3,"backlog":0})",
                   true, now),
            FoldResult::folded);
  EXPECT_EQ(t.fold("mwd/v1/rig-a/w1/survey/latest", survey_payload("rig-a", "w1", kLog, 3), true, now),
            FoldResult::folded);
  EXPECT_EQ(t.fold("mwd/v1/rig-a/w1/qc",
                   R"({"rig":"rig-a","well":"w1","class":"QC","time":"2026-07-02T14:03:30Z",)"
                   R"("live":{"pass":false,"gravity":false,"field":true,"dip":true},"station":{"id":3,"pass":true}})",
                   true, now),
            FoldResult::folded);
  EXPECT_EQ(
      t.fold("mwd/v1/rig-a/w1/fit",
             R"({"rig":"rig-a","well":"w1","class":"FIT","time":"2026-07-02T13:03:21Z","accepted":true,"fit_id":2})",
             true, now),
      FoldResult::folded);
  EXPECT_EQ(t.fold("mwd/v1/rig-b/w9/online", "false", false, now), FoldResult::folded);
  ASSERT_EQ(t.rows().size(), 2u);
  EXPECT_EQ(t.messages(), 6u);
  EXPECT_EQ(t.malformed(), 0u);

  const RigRow& a = t.rows().begin()->second;
  EXPECT_EQ(a.rig, "rig-a");
  EXPECT_EQ(a.well, "w1");
  ASSERT_TRUE(a.online && a.link && a.survey && a.qc && a.fit);
  EXPECT_TRUE(*a.online);
  EXPECT_TRUE(std::isnan(a.online_at));  // retained: when it was set is not known
  EXPECT_EQ(a.link->tool, "up");
  EXPECT_EQ(*a.link->backlog, 0u);
  EXPECT_EQ(a.survey->id, 3u);
  EXPECT_EQ(a.survey->log_id, kLog);
  EXPECT_DOUBLE_EQ(*a.survey->md_m, 1500.25);
  EXPECT_TRUE(*a.survey->qc_pass);
  EXPECT_TRUE(a.qc->field && a.qc->dip && !a.qc->gravity);
  EXPECT_EQ(*a.fit_in_force(), 2u);

  const std::string line = row_line(a, now);
  EXPECT_EQ(line,
            "rig-a/w1             online  up               0     #3  1500.2  45.13 123.45 pass   9s FAIL BD    1s "
            "#2 ok         1h");
  const auto lines = table_lines(t, now);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("RIG/WELL", 0), 0u);
  EXPECT_NE(lines[2].find("rig-b/w9"), std::string::npos);
  EXPECT_NE(lines[2].find("OFFLINE"), std::string::npos);
  // The link of an uplink gone offline is only the last known: in parentheses.
  t.fold("mwd/v1/rig-a/w1/online", "false", false, now);
  EXPECT_NE(row_line(t.rows().begin()->second, now).find(" OFFLINE (up)  "), std::string::npos);
  for (const auto& l : lines) EXPECT_LE(l.size(), 117u) << l;
}

TEST(UplinkWatchFold, LatestSurveyIsTheHighestIdOfItsLogAndTheNewestOfAnotherLog) {
  Table t;
  const char* topic = "mwd/v1/r/w/survey";
  t.fold("mwd/v1/r/w/survey/latest", survey_payload("r", "w", kLog, 5), true, kT0);
  t.fold(topic, survey_payload("r", "w", kLog, 4), false, kT0);  // a backlog re-sent: not newer
  EXPECT_EQ(t.rows().begin()->second.survey->id, 5u);
  t.fold(topic, survey_payload("r", "w", kLog, 6), false, kT0);
  EXPECT_EQ(t.rows().begin()->second.survey->id, 6u);
  // A new log (the state directory was replaced): its survey 1 is the latest.
  t.fold(topic, survey_payload("r", "w", "11111111-2222-4333-8444-555555555555", 1, "2026-07-02T15:00:00Z"), false,
         kT0);
  EXPECT_EQ(t.rows().begin()->second.survey->id, 1u);
  // ...and an older survey of the old log does not replace it.
  t.fold(topic, survey_payload("r", "w", kLog, 7, "2026-07-02T14:10:00Z"), false, kT0);
  EXPECT_EQ(t.rows().begin()->second.survey->id, 1u);
}

TEST(UplinkWatchFold, ARefusedRefitKeepsTheFitInForce) {
  Table t;
  t.fold("mwd/v1/r/w/fit",
         R"({"rig":"r","well":"w","class":"FIT","time":"2026-07-02T14:03:21Z","accepted":true,"fit_id":4})", true, kT0);
  t.fold("mwd/v1/r/w/fit",
         R"({"rig":"r","well":"w","class":"FIT","time":"2026-07-02T14:03:51Z","accepted":false,"reason":"rank"})",
         false, kT0 + 30);
  const RigRow& r = t.rows().begin()->second;
  EXPECT_FALSE(r.fit->accepted);
  EXPECT_EQ(*r.fit_in_force(), 4u);
  EXPECT_NE(row_line(r, kT0 + 30).find("REFUSED #4"), std::string::npos);
  const auto j = row_json(r, kT0 + 30);
  EXPECT_EQ(j["fit"]["in_force"], 4);
  EXPECT_EQ(j["fit"]["accepted"], false);
  EXPECT_EQ(j["fit"]["reason"], "rank");
}

TEST(UplinkWatchFold, WithoutAFitLineTheLiveFramesNameTheFit) {
  Table t;
  t.fold("mwd/v1/r/w/live/latest",
         R"({"rig":"r","well":"w","class":"SURVEY","time":"2026-07-02T14:03:21Z","fit_id":7})", true, kT0);
  EXPECT_EQ(*t.rows().begin()->second.fit_in_force(), 7u);
  t.fold("mwd/v1/r/w/live/latest",
         R"({"rig":"r","well":"w","class":"SURVEY","time":"2026-07-02T14:03:22Z","fit_id":null})", true, kT0);
  EXPECT_FALSE(t.rows().begin()->second.fit_in_force());
  t.fold("mwd/v1/r/w/link", R"({"rig":"r","well":"w","class":"LINK","mwdd":"connected","tool":null})", true, kT0);
  EXPECT_NE(row_line(t.rows().begin()->second, kT0).find(" no status "), std::string::npos);
  EXPECT_NE(row_line(t.rows().begin()->second, kT0).find("none"), std::string::npos);
}

TEST(UplinkWatchFold, MalformedPayloadsAreCountedNeverThrown) {
  Table t;
  const double now = kT0;
  const std::string bad[][2] = {
      {"mwd/v1/r/w/online", "yes"},
      {"mwd/v1/r/w/qc", "{not json"},
      {"mwd/v1/r/w/qc", "[1,2]"},
      {"mwd/v1/r/w/qc", R"({"rig":"r","well":"w","class":"QC","live":7,"station":null})"},
      {"mwd/v1/r/w/link", R"({"rig":"other","well":"w","class":"LINK","mwdd":"connected"})"},
      {"mwd/v1/r/w/link", R"({"rig":"r","well":"w","class":"LINK","mwdd":5})"},
      {"mwd/v1/r/w/survey", R"({"rig":"r","well":"w","log_id":"x","survey":{"id":-3}})"},
      {"mwd/v1/r/w/survey", R"({"rig":"r","well":"w","log_id":"x","survey":{"id":"3"}})"},
      {"mwd/v1/r/w/survey/latest", R"({"rig":"r","well":"w","survey":{"id":3}})"},
      {"mwd/v1/r/w/fit", R"({"rig":"r","well":"w","class":"FIT","accepted":true})"},
      {"mwd/v1/r/w/fit", R"({"rig":"r","well":"w","class":"VECTOR","accepted":true,"fit_id":1})"},
      {"mwd/v1/r/w/live/latest", std::string("\xff\xfe\x00", 3)},
      {"mwd/v1/bad name/w/online", "true"},
      {"mwd/v1/r/online", "true"},
  };
  for (const auto& b : bad) EXPECT_EQ(t.fold(b[0], b[1], false, now), FoldResult::malformed) << b[0] << " " << b[1];
  EXPECT_EQ(t.malformed(), std::size(bad));
  ASSERT_EQ(t.rows().size(), 1u);  // bad topics make no row
  EXPECT_EQ(t.rows().begin()->second.malformed, std::size(bad) - 2);
  EXPECT_NE(t.last_malformed().find("mwd/v1/r/online"), std::string::npos);
  // Nothing was folded: every column is "-" or unknown.
  const RigRow& r = t.rows().begin()->second;
  EXPECT_FALSE(r.online || r.link || r.survey || r.qc || r.fit);
  EXPECT_EQ(row_json(r, now)["malformed"].get<std::uint64_t>(), std::size(bad) - 2);
  // Other topics and cleared retained values are ignored, not malformed.
  EXPECT_EQ(t.fold("mwd/v1/r/w/something-new", "1", false, now), FoldResult::ignored);
  EXPECT_EQ(t.fold("mwd/v1/r/w/fit", "", true, now), FoldResult::ignored);
  EXPECT_EQ(t.fold("other/r/w/fit", "{}", true, now), FoldResult::ignored);
  EXPECT_EQ(t.malformed(), std::size(bad));
}

TEST(UplinkWatchFormat, RowsFitAndMarkWhatIsNotKnown) {
  Table t;
  const std::string rig(64, 'R'), well(64, 'w');
  t.fold(
      "mwd/v1/" + rig + "/" + well + "/link",
      R"({"rig":")" + rig + R"(","well":")" + well +
          R"(","class":"LINK","time":"2026-07-02T14:03:21Z","mwdd":"disconnected","tool":null,"log_id":"","acked_id":0,"backlog":12345})",
      true, kT0);
  const std::string line = row_line(t.rows().begin()->second, kT0);
  EXPECT_EQ(line.size(), 117u);
  EXPECT_EQ(line.substr(0, 21), std::string(19, 'R') + "~ ");
  EXPECT_NE(line.find("?       NO MWDD      12345      -"), std::string::npos) << line;
  const auto j = row_json(t.rows().begin()->second, kT0);
  EXPECT_EQ(j["rig"], rig);
  EXPECT_TRUE(j["online"].is_null());
  EXPECT_TRUE(j["link"]["tool"].is_null());
  EXPECT_EQ(j["link"]["backlog"], 12345);
  EXPECT_TRUE(j["survey"].is_null());
  EXPECT_EQ(j["link"]["age_s"], 0.0);
}

TEST(UplinkWatchFormat, JsonRowCarriesTheSurveyIdentityAndAges) {
  Table t;
  t.fold("mwd/v1/r/w/survey", survey_payload("r", "w", kLog, 9, "2026-07-02T14:03:21.000Z", false), false, kT0);
  t.fold("mwd/v1/r/w/online", "false", false, kT0 + 1);
  const auto j = row_json(t.rows().begin()->second, kT0 + 61);
  EXPECT_EQ(j["survey"]["log_id"], kLog);
  EXPECT_EQ(j["survey"]["id"], 9);
  EXPECT_EQ(j["survey"]["qc_pass"], false);
  EXPECT_DOUBLE_EQ(j["survey"]["age_s"].get<double>(), 61.0);
  EXPECT_EQ(j["online"], false);
  EXPECT_DOUBLE_EQ(j["online_age_s"].get<double>(), 60.0);
  EXPECT_NE(row_line(t.rows().begin()->second, kT0 + 61).find("FAIL   1m"), std::string::npos);
}

TEST(UplinkWatchBroker, HostAndPort) {
  EXPECT_EQ(parse_broker("broker.example", false).port, 1883);
  EXPECT_EQ(parse_broker("broker.example", true).port, 8883);
  const auto b = parse_broker("127.0.0.1:18830", true);
  EXPECT_EQ(b.host, "127.0.0.1");
  EXPECT_EQ(b.port, 18830);
  EXPECT_EQ(parse_broker("[::1]:1884", false).host, "::1");
  EXPECT_EQ(parse_broker("[::1]:1884", false).port, 1884);
  EXPECT_EQ(parse_broker("::1", false).host, "::1");
  EXPECT_THROW(parse_broker("host:", false), mwd::tools::UsageError);
  EXPECT_THROW(parse_broker("host:0", false), mwd::tools::UsageError);
  EXPECT_THROW(parse_broker("host:1883x", false), mwd::tools::UsageError);
  EXPECT_THROW(parse_broker(":1883", false), mwd::tools::UsageError);
  EXPECT_THROW(parse_broker("[::1", false), mwd::tools::UsageError);
}

}  // namespace
