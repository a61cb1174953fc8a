// mwd-uplink's pure parts: the acknowledgement window (the cursor moves only
// over an unbroken run of PUBACKs), the cursor file, the topics and payloads,
// and the configuration's refusals.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "daemon/base/config_reader.hpp"
#include "uplink/ack_window.hpp"
#include "uplink/survey_cursor.hpp"
#include "uplink/topics.hpp"
#include "uplink/uplink_config.hpp"

namespace mwd::uplink {
namespace {

TEST(AckWindow, CursorMovesOnlyOverAnUnbrokenRunOfAcknowledgements) {
  AckWindow w;
  w.reset(10);
  ASSERT_TRUE(w.published(101, 11));
  ASSERT_TRUE(w.published(102, 12));
  ASSERT_TRUE(w.published(103, 14));  // 13 was never logged: a gap in the ids
  EXPECT_EQ(w.in_flight(), 3u);
  EXPECT_FALSE(w.acknowledged(102));  // 11 still open
  EXPECT_EQ(w.cursor(), 10u);
  EXPECT_FALSE(w.acknowledged(103));
  EXPECT_EQ(w.cursor(), 10u);
  EXPECT_TRUE(w.acknowledged(101));  // closes the run: 11, 12, 14
  EXPECT_EQ(w.cursor(), 14u);
  EXPECT_EQ(w.in_flight(), 0u);
}

TEST(AckWindow, UnknownAndRepeatedAcknowledgementsAreIgnored) {
  AckWindow w;
  w.reset(0);
  ASSERT_TRUE(w.published(7, 1));
  EXPECT_FALSE(w.acknowledged(8));  // not a survey
  EXPECT_TRUE(w.acknowledged(7));
  EXPECT_FALSE(w.acknowledged(7));  // twice
  EXPECT_EQ(w.cursor(), 1u);
}

TEST(AckWindow, IdsMustRiseAndAResetForgetsWhatWasInFlight) {
  AckWindow w;
  w.reset(5);
  EXPECT_FALSE(w.published(1, 5));  // at the cursor
  ASSERT_TRUE(w.published(1, 6));
  EXPECT_FALSE(w.published(2, 6));  // not above the last
  w.reset(5);                       // connection lost: 6 goes again
  EXPECT_EQ(w.in_flight(), 0u);
  EXPECT_FALSE(w.acknowledged(1));  // a PUBACK of the old connection moves nothing
  EXPECT_EQ(w.cursor(), 5u);
  ASSERT_TRUE(w.published(1, 6));  // the same message id again, after the reset
  EXPECT_TRUE(w.acknowledged(1));
  EXPECT_EQ(w.cursor(), 6u);
}

TEST(AckWindow, MessageIdsThatComeRoundAgainAreTrackedAfresh) {
  AckWindow w;
  w.reset(0);
  std::uint64_t id = 0;
  for (int round = 0; round < 3; ++round)
    for (int mid = 1; mid <= 65535; mid += 997) {
      ASSERT_TRUE(w.published(mid, ++id));
      ASSERT_TRUE(w.acknowledged(mid));
      ASSERT_EQ(w.cursor(), id);
    }
}

std::string temp_dir() {
  char tmpl[] = "/tmp/uplink-unit-XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  return d ? d : "/tmp";
}

TEST(CursorFile, RoundTripsAndAMissingFileIsAFreshStart) {
  const std::string dir = temp_dir();
  CursorFile f(dir);
  std::string error;
  SurveyCursor c = f.load(error);
  EXPECT_TRUE(error.empty());
  EXPECT_EQ(c.acked_id, 0u);
  EXPECT_TRUE(c.log_id.empty());
  ASSERT_TRUE(f.save({"3f2b8c1e-9a4d-4e6f-b2c7-0d1e2f3a4b5c", 4711}, error)) << error;
  c = f.load(error);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_EQ(c.log_id, "3f2b8c1e-9a4d-4e6f-b2c7-0d1e2f3a4b5c");
  EXPECT_EQ(c.acked_id, 4711u);
}

TEST(CursorFile, ADamagedFileIsMovedAsideAndStartsFromTheFirstSurvey) {
  const std::string dir = temp_dir();
  CursorFile f(dir);
  std::string error;
  ASSERT_TRUE(f.save({"3f2b8c1e-9a4d-4e6f-b2c7-0d1e2f3a4b5c", 12}, error));
  std::string line = format_cursor({"3f2b8c1e-9a4d-4e6f-b2c7-0d1e2f3a4b5c", 12});
  line.replace(line.find(":12,"), 4, ":99,");  // the checksum no longer matches
  std::ofstream(f.path()) << line << '\n';
  const SurveyCursor c = f.load(error);
  EXPECT_EQ(c.acked_id, 0u);
  EXPECT_NE(error.find("checksum"), std::string::npos) << error;
  EXPECT_NE(error.find("moved aside"), std::string::npos) << error;
  EXPECT_NE(::access(f.path().c_str(), F_OK), 0);  // no longer in the way
}

TEST(CursorFile, AnOversizeFileIsNotACursorAndIsMovedAside) {
  const std::string dir = temp_dir();
  CursorFile f(dir);
  std::ofstream(f.path()) << std::string(5000, ' ') << '\n';
  std::string error;
  const SurveyCursor c = f.load(error);
  EXPECT_EQ(c.acked_id, 0u);
  EXPECT_NE(error.find("longer than 4096 bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("moved aside"), std::string::npos) << error;
  EXPECT_NE(::access(f.path().c_str(), F_OK), 0);
}

TEST(CursorFile, ParseRefusesWhatIsNotACursor) {
  SurveyCursor c;
  std::string why;
  EXPECT_FALSE(parse_cursor("{}", c, why));
  std::string bad = format_cursor({"not-a-uuid", 1});
  EXPECT_FALSE(parse_cursor(bad, c, why));
  EXPECT_NE(why.find("log_id"), std::string::npos) << why;
}

TEST(Topics, NamesAndPayloadsKeepTheRecordsBytes) {
  const Topics t("rig-7", "A-12");
  EXPECT_EQ(t.survey, "mwd/v1/rig-7/A-12/survey");
  EXPECT_EQ(t.survey_latest, "mwd/v1/rig-7/A-12/survey/latest");
  EXPECT_EQ(t.live, "mwd/v1/rig-7/A-12/live/latest");
  EXPECT_EQ(t.online, "mwd/v1/rig-7/A-12/online");
  const Payloads p("rig-7", "A-12");
  const std::string rec = R"({"format":"mwdd-survey","version":1,"id":3,"md_m":12.500,"crc32":"01234567"})";
  EXPECT_EQ(p.survey("L", rec), std::string(R"({"rig":"rig-7","well":"A-12","log_id":"L","survey":)") + rec + "}");
  EXPECT_EQ(p.line(R"({"class":"FIT","fit_id":2})"), R"({"rig":"rig-7","well":"A-12","class":"FIT","fit_id":2})");
  const std::string line = std::string(R"({"class":"SURVEY_RECORD","survey":)") + rec + "}";
  EXPECT_EQ(survey_record_of(line), rec);
  EXPECT_TRUE(survey_record_of(R"({"class":"SURVEY","survey":{}})").empty());
  EXPECT_TRUE(survey_record_of(R"({"class":"SURVEY_RECORD","survey":{"id":1})").empty());  // cut short
}

TEST(TopicName, RefusesWhatWouldChangeTheTopic) {
  EXPECT_EQ(check_topic_name("NO-15-9-F-12_b.2"), "");
  for (const char* bad : {"", "a/b", "a+", "#", "$SYS", "rig 7", "tab\tx", "\x01"})
    EXPECT_NE(check_topic_name(bad), "") << bad;
  EXPECT_NE(check_topic_name(std::string(65, 'a')), "");
}

std::string refusal(const std::string& toml) {
  try {
    load_uplink_config_string(toml, "test.toml");
  } catch (const daemon::ConfigError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kSite = "[site]\nrig = \"rig-7\"\nwell = \"A-12\"\n";

TEST(UplinkConfig, DefaultsAndDerivedValues) {
  const UplinkConfig c = load_uplink_config_string(kSite, "test.toml");
  EXPECT_EQ(c.host, "127.0.0.1");
  EXPECT_EQ(c.port, 1883);
  EXPECT_EQ(c.client_id, "mwd-uplink-rig-7-A-12");
  EXPECT_DOUBLE_EQ(c.live_rate_hz, 1.0);
  EXPECT_TRUE(c.loopback_broker());
}

TEST(UplinkConfig, RefusalsNameTheKeyAndTheReason) {
  EXPECT_NE(refusal("[site]\nwell = \"w\"\n").find("site.rig"), std::string::npos);
  EXPECT_NE(refusal("[site]\nrig = \"a/b\"\nwell = \"w\"\n").find("'/'"), std::string::npos);
  EXPECT_NE(refusal(std::string(kSite) + "[broker]\nport = 70000\n").find("broker.port"), std::string::npos);
  const std::string clear = refusal(std::string(kSite) + "[broker]\nhost = \"10.1.2.3\"\n[auth]\nusername = \"u\"\n");
  EXPECT_NE(clear.find("auth.username"), std::string::npos) << clear;
  EXPECT_NE(clear.find("clear text"), std::string::npos) << clear;
  const std::string ca = refusal(std::string(kSite) + "[tls]\nenabled = true\nca_file = \"/nonexistent/ca.pem\"\n");
  EXPECT_NE(ca.find("tls.ca_file"), std::string::npos) << ca;
  EXPECT_NE(ca.find("No such file"), std::string::npos) << ca;
  EXPECT_NE(refusal(std::string(kSite) + "[tls]\nenabled = true\n").find("is required"), std::string::npos);
  EXPECT_NE(refusal(std::string(kSite) + "[broker]\nhostname = \"x\"\n").find("hostname"), std::string::npos);
  EXPECT_NE(refusal(std::string(kSite) + "[log]\nlevel = \"loud\"\n").find("log.level"), std::string::npos);
  EXPECT_EQ(load_uplink_config_string(std::string(kSite) + "[log]\nlevel = \"debug\"\n", "t").log_level,
            daemon::log::Level::debug);
}

TEST(UplinkConfig, PasswordFileMustBePrivateAndIsNeverInTheMessage) {
  const std::string dir = temp_dir();
  const std::string pw = dir + "/password";
  std::ofstream(pw) << "s3cret-Value\n";
  ::chmod(pw.c_str(), 0644);
  const std::string base = std::string(kSite) + "[auth]\nusername = \"u\"\npassword_file = \"" + pw + "\"\n";
  const std::string open_file = refusal(base);
  EXPECT_NE(open_file.find("readable by others"), std::string::npos) << open_file;
  EXPECT_EQ(open_file.find("s3cret"), std::string::npos);
  ::chmod(pw.c_str(), 0600);
  const UplinkConfig c = load_uplink_config_string(base, "test.toml");
  EXPECT_EQ(c.password, "s3cret-Value");
  EXPECT_NE(refusal(std::string(kSite) + "[auth]\nusername = \"u\"\npassword_file = \"" + dir + "/none\"\n")
                .find("No such file"),
            std::string::npos);
}

}  // namespace
}  // namespace mwd::uplink
