#include "web/page_command.hpp"

#include <gtest/gtest.h>

#include <string>

using mwd::web::PageCommand;
using mwd::web::parse_page_command;
using mwd::web::token_equal;
using Outcome = PageCommand::Outcome;

namespace {
const std::string kToken = "0123456789abcdef0123";
}

TEST(WebPageCommand, SurveyWithTheTokenIsForwardedWithoutIt) {
  const PageCommand c = parse_page_command(
      R"({"cmd":"survey","id":7,"md_m":1234.5,"force":true,"token":"0123456789abcdef0123"})", true, kToken);
  ASSERT_EQ(c.outcome, Outcome::forward) << c.error;
  EXPECT_EQ(c.id, 7);
  EXPECT_EQ(c.line, "{\"cmd\":\"survey\",\"force\":true,\"md_m\":1234.5000}\n");
  EXPECT_EQ(c.line.find("token"), std::string::npos);
  EXPECT_EQ(c.summary, "survey md_m=1234.5000 force=true");
}

TEST(WebPageCommand, CalibrateNeedsItsAzimuth) {
  PageCommand c = parse_page_command(R"({"cmd":"calibrate","reference_azimuth_deg":30,"token":"0123456789abcdef0123"})",
                                     true, kToken);
  ASSERT_EQ(c.outcome, Outcome::forward) << c.error;
  EXPECT_EQ(c.line, "{\"cmd\":\"calibrate\",\"reference_azimuth_deg\":30.0000}\n");
  c = parse_page_command(R"({"cmd":"calibrate","token":"0123456789abcdef0123"})", true, kToken);
  EXPECT_EQ(c.outcome, Outcome::invalid);
  c = parse_page_command(R"({"cmd":"calibrate","reference_azimuth_deg":360,"token":"0123456789abcdef0123"})", true,
                         kToken);
  EXPECT_EQ(c.outcome, Outcome::invalid);
}

TEST(WebPageCommand, RefusedWithoutCommandsOrToken) {
  PageCommand c = parse_page_command(R"({"cmd":"survey","id":1})", false, "");
  EXPECT_EQ(c.outcome, Outcome::refused);
  EXPECT_NE(c.error.find("commands are off"), std::string::npos);
  EXPECT_EQ(c.id, 1);
  c = parse_page_command(R"({"cmd":"survey","id":2})", true, kToken);
  EXPECT_EQ(c.outcome, Outcome::refused);
  EXPECT_NE(c.error.find("needs the token"), std::string::npos);
  c = parse_page_command(R"({"cmd":"survey","id":3,"token":"0123456789abcdef0124"})", true, kToken);
  EXPECT_EQ(c.outcome, Outcome::refused);
  EXPECT_EQ(c.error, "wrong token");
  EXPECT_TRUE(c.line.empty());
}

TEST(WebPageCommand, AnythingElseIsInvalid) {
  for (const char* bad :
       {"", "garbage", "[1,2]", "{\"cmd\":5}", "{\"cmd\":\"status\"}", "{\"cmd\":\"watch\"}",
        R"({"cmd":"survey","md_m":"deep"})", R"({"cmd":"survey","md_m":-1})", R"({"cmd":"survey","md_m":1e300})",
        R"({"cmd":"survey","force":1})", R"({"cmd":"survey","id":1.5})", R"({"cmd":"survey","id":"x"})",
        R"({"cmd":"survey","extra":1})", R"({"cmd":"survey","token":5})", "{\"cmd\":\"survey\"", "\xff\xfe{}"}) {
    const PageCommand c = parse_page_command(bad, true, kToken);
    EXPECT_EQ(c.outcome, Outcome::invalid) << bad;
    EXPECT_FALSE(c.error.empty()) << bad;
  }
}

TEST(WebPageCommand, TokenComparison) {
  EXPECT_TRUE(token_equal("abc", "abc"));
  EXPECT_FALSE(token_equal("abd", "abc"));
  EXPECT_FALSE(token_equal("ab", "abc"));
  EXPECT_FALSE(token_equal("abcd", "abc"));
  EXPECT_FALSE(token_equal("", "")) << "no token configured matches nothing";
}
