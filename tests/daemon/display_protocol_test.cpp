#include "daemon/display_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/json_writer.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd::daemon {
namespace {

using nlohmann::json;

TEST(DisplayProtocol, SurveyLineIsOneJsonObjectWithTheDocumentedFields) {
  ProcessorConfig cfg;
  cfg.north.declination_deg = 5.0;
  FrameProcessor proc(cfg);
  test::SyntheticTool tool(1);
  test::SyntheticStation st;
  st.inclination_deg = 45.0;
  st.azimuth_deg = 359.0;
  const ProcessedFrame p = proc.process(tool.frame(st, 90.0, 1'000'000));
  char buf[OutputLine::kCapacity];
  const std::size_t n = format_survey(p, 0, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  ASSERT_EQ(buf[n - 1], '\n');
  ASSERT_EQ(std::string_view(buf, n - 1).find('\n'), std::string_view::npos);
  const json j = json::parse(std::string_view(buf, n));
  EXPECT_EQ(j["class"], "SURVEY");
  EXPECT_EQ(j["valid"], true);
  EXPECT_NEAR(j["inc"].get<double>(), 45.0, 1e-3);
  EXPECT_NEAR(j["azi_raw"]["mag"].get<double>(), 359.0, 1e-3);
  EXPECT_NEAR(j["azi_raw"]["true"].get<double>(), 4.0, 1e-3);
  EXPECT_EQ(j["toolface_kind"], "gravity");
  EXPECT_TRUE(j["fit_id"].is_null());
  EXPECT_EQ(j["flags"]["no_fit"], true);
  EXPECT_EQ(j["flags"]["fit_stale"], false);
  EXPECT_EQ(j["time"].get<std::string>().size(), kUtcTextLength);
}

TEST(DisplayProtocol, InvalidFrameSaysWhy) {
  FrameProcessor proc(ProcessorConfig{});
  Frame f;
  f.h = {1, 2, 3};
  const ProcessedFrame p = proc.process(f);
  char buf[OutputLine::kCapacity];
  const json j = json::parse(std::string_view(buf, format_survey(p, 0, buf, sizeof buf)));
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["reason"], "accelerometer vector is zero");
}

TEST(DisplayProtocol, TimeIsUtcIso8601WithMicroseconds) {
  char buf[kUtcTextLength + 1];
  EXPECT_EQ(format_utc(1'765'000'000'123'456'789, buf), kUtcTextLength);
  EXPECT_STREQ(buf, "2025-12-06T05:46:40.123456Z");
  format_utc(-1'000, buf);  // just before the epoch
  EXPECT_STREQ(buf, "1969-12-31T23:59:59.999999Z");
}

TEST(JsonWriter, EscapesAndReportsOverflow) {
  char buf[64];
  JsonWriter w(buf, sizeof buf);
  w.begin().field("s", std::string_view("a\"b\\c\n")).field("x", -0.00001, 3).end();
  const std::size_t n = w.finish_line();
  const json j = json::parse(std::string_view(buf, n));
  EXPECT_EQ(j["s"], "a\"b\\c\n");
  EXPECT_EQ(std::string_view(buf, n).find("-0"), std::string_view::npos);
  char tiny[8];
  JsonWriter t(tiny, sizeof tiny);
  t.begin().field("long_key", 1).end();
  EXPECT_EQ(t.finish_line(), 0u);
}

TEST(DisplayProtocol, StatusAndErrorLinesParse) {
  StatusReport s;
  s.link_description = "rtu /dev/ttyUSB0";
  s.link_error = "timeout \"x\"";
  s.link.crc_errors = 3;
  char buf[OutputLine::kCapacity];
  const json st = json::parse(std::string_view(buf, format_status(s, buf, sizeof buf)));
  EXPECT_EQ(st["class"], "STATUS");
  EXPECT_EQ(st["link"]["crc_errors"], 3);
  const json e = json::parse(std::string_view(buf, format_error("bad command", "not valid JSON", buf, sizeof buf)));
  EXPECT_EQ(e["class"], "ERROR");
}

}  // namespace
}  // namespace mwd::daemon
