// The JSON writer: structure, escaping, overflow, string mode, pretty layout.
#include "text/json_writer.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace mwd::text {
namespace {

using nlohmann::json;

TEST(JsonWriter, EscapesAndReportsOverflow) {
  char buf[64];
  JsonWriter w(buf, sizeof buf);
  w.begin().field("s", std::string_view("a\"b\\c\n")).field("x", -0.00001, 3).end();
  const std::size_t n = w.finish_line();
  EXPECT_EQ(std::string_view(buf, n), "{\"s\":\"a\\\"b\\\\c\\u000a\",\"x\":0.000}\n");
  EXPECT_EQ(json::parse(std::string_view(buf, n))["s"], "a\"b\\c\n");
  char tiny[8];
  JsonWriter t(tiny, sizeof tiny);
  t.begin().field("long_key", 1).end();
  EXPECT_FALSE(t.ok());
  EXPECT_EQ(t.finish_line(), 0u);
}

TEST(JsonWriter, WritesEveryKindOfMemberCompactly) {
  std::string out = "kept ";
  {
    JsonWriter w(out);
    w.begin().field("s", "x").field("t", true).field("i", std::int64_t{-5});
    w.field("u", std::uint64_t{18446744073709551615u});
    w.field("f", 2.5, 2).exact_field("e", 0.1).null_field("n").raw_field("r", "[1]");
    w.object("o").field("a", 1).end();
    w.array("v").element(1.0, 1).exact_element(-0.0).begin().end().end_array();
    w.array("empty").end_array();
    w.end();
    EXPECT_EQ(w.written().substr(0, 5), "{\"s\":");
    EXPECT_GT(w.finish_line(), 0u);
  }
  EXPECT_EQ(out,
            "kept {\"s\":\"x\",\"t\":true,\"i\":-5,\"u\":18446744073709551615,\"f\":2.50,\"e\":0.1,\"n\":null,"
            "\"r\":[1],\"o\":{\"a\":1},\"v\":[1.0,-0.0,{}],\"empty\":[]}\n");
}

TEST(JsonWriter, StringModeGrowsPastAnyCapacity) {
  std::string out;
  const std::string long_text(10000, 'a');
  {
    JsonWriter w(out);
    w.begin().field("a", long_text).field("b", long_text).end();
  }  // the destructor cuts the string to what was written
  EXPECT_EQ(out.size(), 2 * 10000 + 15u);
  EXPECT_EQ(json::parse(out)["b"], long_text);
}

TEST(JsonWriter, PrettyPutsEachMemberOnItsOwnLine) {
  std::string out;
  JsonWriter w(out);
  w.pretty(1).begin().field("a", 1).array("c").exact_element(1.5).exact_element(2.0).end_array();
  w.object("o").field("k", "v").end().array("none").end_array().object("nothing").end();
  w.array("objects").begin().field("x", 1).end().end_array().end();
  w.finish_line();
  EXPECT_EQ(out,
            "{\n \"a\": 1,\n \"c\": [\n  1.5,\n  2.0\n ],\n \"o\": {\n  \"k\": \"v\"\n },\n \"none\": [],\n"
            " \"nothing\": {},\n \"objects\": [\n  {\n   \"x\": 1\n  }\n ]\n}\n");
  // The layout nlohmann's dump(1) gives the same document.
  EXPECT_EQ(out, nlohmann::ordered_json::parse(out).dump(1) + "\n");
}

}  // namespace
}  // namespace mwd::text
