// The stand average: the mean and spread of the raw counts over the asked
// time, the temperature of the frames that carried one, saturation counted.
#include "daemon/raw_average.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace mwd::daemon {
namespace {

drivers::RawFrame frame(std::int64_t t_ms, std::int16_t gx, std::int16_t temperature, std::uint16_t status = 0) {
  drivers::RawFrame f;
  f.mono_ns = t_ms * 1'000'000;
  f.utc_ns = 1'800'000'000'000'000'000 + f.mono_ns;
  f.g = {gx, 100, -16000};
  f.h = {8000, -4000, 15000};
  f.temperature = temperature;
  f.status = status;
  return f;
}

TEST(RawAverager, AveragesTheFramesOfTheAskedTime) {
  RawAverager a;
  EXPECT_FALSE(a.add(frame(0, 1, 0))) << "idle: nothing is taken";
  a.start(0.1, 4711);
  // 20 ms apart: the average is complete at the frame 100 ms after the first.
  const std::int16_t gx[] = {10, 12, 14, 16, 18, 20};
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(a.add(frame(20 * i, gx[i], i == 2 ? drivers::kNoTemperature : 8000)));
  ASSERT_TRUE(a.add(frame(100, gx[5], 8100, 0x0001)));
  EXPECT_FALSE(a.active());
  const RawAverage& r = a.result();
  EXPECT_EQ(r.frames, 6u);
  EXPECT_DOUBLE_EQ(r.seconds, 0.1);
  EXPECT_DOUBLE_EQ(r.g[0], 15.0);
  EXPECT_NEAR(r.g_sd[0], std::sqrt(14.0), 1e-12);  // 10..20 by 2: sample variance 14
  EXPECT_DOUBLE_EQ(r.g_sd[1], 0.0);
  EXPECT_EQ(r.temperature_frames, 5u);
  EXPECT_DOUBLE_EQ(r.temperature_c, (4 * 80.0 + 81.0) / 5.0);
  EXPECT_EQ(r.saturated_frames, 1u);
  char buf[1024];
  const auto j = nlohmann::json::parse(std::string(buf, format_average(r, buf, sizeof buf)));
  EXPECT_EQ(j["class"], "AVERAGE");
  EXPECT_EQ(j["id"], 4711) << "the request's id, for the client that asked";
  EXPECT_EQ(j["frames"], 6);
  EXPECT_DOUBLE_EQ(j["g"][0].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(j["temp_c"].get<double>(), 80.2);
  EXPECT_EQ(j["saturated_frames"], 1);
}

TEST(RawAverager, FramesTheSurveyRejectedAreNotAveraged) {
  RawAverager a;
  a.start(0.1);
  EXPECT_FALSE(a.add(frame(0, 10, 8000)));
  EXPECT_FALSE(a.add(frame(50, 30000, 8000), false));  // rejected: time moves on, counts are not taken
  ASSERT_TRUE(a.add(frame(100, 20, 8000)));
  EXPECT_EQ(a.result().frames, 2u);
  EXPECT_DOUBLE_EQ(a.result().g[0], 15.0);
}

TEST(RawAverager, WithoutATemperatureTheLineSaysNull) {
  RawAverager a;
  a.start(0.1);
  a.add(frame(0, 1, drivers::kNoTemperature));
  ASSERT_TRUE(a.add(frame(150, 1, drivers::kNoTemperature)));
  char buf[1024];
  const auto j = nlohmann::json::parse(std::string(buf, format_average(a.result(), buf, sizeof buf)));
  EXPECT_TRUE(j["temp_c"].is_null());
}

}  // namespace
}  // namespace mwd::daemon
