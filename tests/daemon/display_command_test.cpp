#include "daemon/display_command.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mwd::daemon {
namespace {

TEST(DisplayCommand, ParsesTheThreeCommands) {
  auto s = parse_display_command(R"({"cmd":"status"})");
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.command.kind, DisplayCommand::Kind::status);
  auto w = parse_display_command(R"({"cmd":"watch","rate_hz":5})");
  ASSERT_TRUE(w.ok);
  EXPECT_EQ(w.command.kind, DisplayCommand::Kind::watch);
  EXPECT_DOUBLE_EQ(w.command.rate_hz, 5.0);
  auto c = parse_display_command(R"({"cmd":"calibrate","reference_azimuth_deg":30.0})");
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(c.command.kind, DisplayCommand::Kind::calibrate);
  EXPECT_DOUBLE_EQ(c.command.reference_azimuth_deg, 30.0);
}

TEST(DisplayCommand, ParsesTheSurveyCommand) {
  auto a = parse_display_command(R"({"cmd":"survey","md_m":1234.5})");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.command.kind, DisplayCommand::Kind::survey);
  EXPECT_DOUBLE_EQ(a.command.md_m, 1234.5);
  EXPECT_FALSE(a.command.force);
  auto b = parse_display_command(R"({"cmd":"survey","force":true})");
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_TRUE(std::isnan(b.command.md_m));
  EXPECT_TRUE(b.command.force);
  auto n = parse_display_command(R"({"cmd":"survey","md_m":null})");
  ASSERT_TRUE(n.ok) << n.error;
  EXPECT_TRUE(std::isnan(n.command.md_m));
  for (const char* bad : {R"({"cmd":"survey","md_m":"deep"})", R"({"cmd":"survey","md_m":-1})",
                          R"({"cmd":"survey","md_m":60000})", R"({"cmd":"survey","force":"yes"})"}) {
    const auto p = parse_display_command(bad);
    EXPECT_FALSE(p.ok) << bad;
    EXPECT_NE(p.error.find("survey"), std::string::npos) << p.error;
  }
}

TEST(DisplayCommand, ParsesTheProtocol12Commands) {
  auto st = parse_display_command(R"({"cmd":"state"})");
  ASSERT_TRUE(st.ok) << st.error;
  EXPECT_EQ(st.command.kind, DisplayCommand::Kind::state);
  auto all = parse_display_command(R"({"cmd":"surveys"})");
  ASSERT_TRUE(all.ok) << all.error;
  EXPECT_EQ(all.command.kind, DisplayCommand::Kind::surveys);
  EXPECT_EQ(all.command.since, 0u);
  EXPECT_EQ(all.command.limit, DisplayCommand::kDefaultSurveyLimit);
  auto some = parse_display_command(R"({"cmd":"surveys","since":41,"limit":500})");
  ASSERT_TRUE(some.ok) << some.error;
  EXPECT_EQ(some.command.since, 41u);
  EXPECT_EQ(some.command.limit, 500u);
  for (const char* bad :
       {R"({"cmd":"surveys","since":-1})", R"({"cmd":"surveys","since":1.5})", R"({"cmd":"surveys","since":"3"})",
        R"({"cmd":"surveys","limit":0})", R"({"cmd":"surveys","limit":501})", R"({"cmd":"surveys","limit":2.0})"}) {
    const auto p = parse_display_command(bad);
    EXPECT_FALSE(p.ok) << bad;
    EXPECT_NE(p.error.find("surveys:"), std::string::npos) << p.error;
  }
}

TEST(DisplayCommand, ParsesTheAverageCommand) {
  const auto a = parse_display_command(R"({"cmd":"average","seconds":5})");
  ASSERT_TRUE(a.ok) << a.error;
  EXPECT_EQ(a.command.kind, DisplayCommand::Kind::average);
  EXPECT_DOUBLE_EQ(a.command.seconds, 5.0);
  EXPECT_EQ(a.command.request_id, 0u);
  const auto b = parse_display_command(R"({"cmd":"average","seconds":2,"id":123456789012})");
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_EQ(b.command.request_id, 123456789012u);
  EXPECT_FALSE(parse_display_command(R"({"cmd":"average","seconds":2,"id":-1})").ok);
  for (const char* bad : {R"({"cmd":"average"})", R"({"cmd":"average","seconds":"5"})",
                          R"({"cmd":"average","seconds":0.05})", R"({"cmd":"average","seconds":601})"}) {
    const auto p = parse_display_command(bad);
    EXPECT_FALSE(p.ok) << bad;
    EXPECT_NE(p.error.find("average:"), std::string::npos) << p.error;
  }
}

TEST(DisplayCommand, IgnoresUnknownKeys) {
  auto w = parse_display_command(R"({"cmd":"watch","rate_hz":2,"future":{"x":1}})");
  ASSERT_TRUE(w.ok);
  EXPECT_DOUBLE_EQ(w.command.rate_hz, 2.0);
}

TEST(DisplayCommand, RefusesMalformedInputWithAReason) {
  for (const char* bad : {"", "{", "[1,2]", "42", R"({"cmd":7})", R"({"nocmd":1})", R"({"cmd":"reboot"})",
                          R"({"cmd":"watch","rate_hz":"fast"})", R"({"cmd":"watch","rate_hz":-1})",
                          R"({"cmd":"calibrate"})", R"({"cmd":"calibrate","reference_azimuth_deg":null})",
                          R"({"cmd":"calibrate","reference_azimuth_deg":1e300})", "\xff\xfe"}) {
    const auto p = parse_display_command(bad);
    EXPECT_FALSE(p.ok) << bad;
    EXPECT_FALSE(p.error.empty()) << bad;
  }
}

}  // namespace
}  // namespace mwd::daemon
