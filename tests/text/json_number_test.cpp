// Numbers as JSON text: fixed decimals, the shortest round trip, the sign of zero.
#include "text/json_number.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

namespace mwd::text {
namespace {

std::string fixed(double v, int decimals) {
  char buf[kJsonNumberMax];
  return std::string(buf, format_json_fixed(v, decimals, buf));
}

std::string shortest(double v) {
  char buf[kJsonNumberMax];
  return std::string(buf, format_json_shortest(v, buf));
}

TEST(JsonNumber, FixedRoundsTheExactValue) {
  EXPECT_EQ(fixed(1.005, 2), "1.00");  // the double just below 1.005
  EXPECT_EQ(fixed(2.5, 0), "2");       // ties to even
  EXPECT_EQ(fixed(-2.2765, 2), "-2.28");
  EXPECT_EQ(fixed(123.456789, 4), "123.4568");
  EXPECT_EQ(fixed(7.0, 0), "7");
  EXPECT_EQ(fixed(1e300, 1).size(), 303u);  // every digit, never cut to null
}

TEST(JsonNumber, AValueThatRoundsToZeroHasNoSign) {
  EXPECT_EQ(fixed(-0.0, 3), "0.000");
  EXPECT_EQ(fixed(-0.0004, 3), "0.000");
  EXPECT_EQ(fixed(-0.4, 0), "0");
  EXPECT_EQ(fixed(-0.0005001, 3), "-0.001");
  EXPECT_EQ(fixed(-1e-300, 9), "0.000000000");  // the slow path too
  EXPECT_EQ(drop_sign_of_rounded_zero("-0.00"), "0.00");
  EXPECT_EQ(drop_sign_of_rounded_zero("-0.01"), "-0.01");
  EXPECT_EQ(drop_sign_of_rounded_zero("-10"), "-10");
  EXPECT_EQ(drop_sign_of_rounded_zero("0.0"), "0.0");
}

TEST(JsonNumber, NonFiniteIsNull) {
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(fixed(v, 2), "null");
    EXPECT_EQ(shortest(v), "null");
  }
}

TEST(JsonNumber, ShortestHasTheLayoutOfTheSavedFit) {
  EXPECT_EQ(shortest(30.0), "30.0");
  EXPECT_EQ(shortest(-0.0), "-0.0");
  EXPECT_EQ(shortest(0.0), "0.0");
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(17.400000000000002), "17.400000000000002");
  EXPECT_EQ(shortest(0.0001), "0.0001");
  EXPECT_EQ(shortest(0.00001), "1e-05");
  EXPECT_EQ(shortest(-1.25e-7), "-1.25e-07");
  EXPECT_EQ(shortest(1e14), "100000000000000.0");
  EXPECT_EQ(shortest(1e15), "1e+15");
  EXPECT_EQ(shortest(1e16), "1e+16");
  EXPECT_EQ(shortest(1.5e300), "1.5e+300");
  EXPECT_EQ(shortest(5e-324), "5e-324");
}

// Every text reads back as the very double, and (outside the rare doubles
// where nlohmann's Grisu2 does not find the shortest digits) is what
// nlohmann::json wrote for it.
TEST(JsonNumber, ShortestReadsBackExactly) {
  std::mt19937_64 g(3);
  int differ = 0;
  constexpr int kCount = 200000;
  for (int i = 0; i < kCount; ++i) {
    double v;
    if (i % 2) {
      const std::uint64_t bits = g();
      std::memcpy(&v, &bits, sizeof v);
      if (!std::isfinite(v)) continue;
    } else {
      v = std::uniform_real_distribution<double>(-400, 400)(g);
    }
    const std::string text = shortest(v);
    ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    if (text != nlohmann::json(v).dump()) ++differ;
  }
  EXPECT_LT(differ, kCount / 500) << differ << " of " << kCount;
}

}  // namespace
}  // namespace mwd::text
