// mwd-sim's tool model: still periods at the end of a station (toolface
// frozen, noise kept), the "well" scenario, and the well run through the
// station detector as mwdd would see it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/station_detector.hpp"
#include "core/survey.hpp"
#include "sim/tool_model.hpp"

namespace mwd::sim {
namespace {

ToolModelConfig two_stations(double rpm = 10.0) {
  ToolModelConfig c;
  c.rpm = rpm;
  c.stations = {{90.0, 30.0, 35.0, 15.0}, {60.0, 75.0, 35.0, 15.0}};
  return c;
}

TEST(ToolModelStill, ToolfaceIsFrozenForTheLastStillSecondsOfEachStation) {
  const ToolModel m(two_stations());
  std::size_t station = 99;
  bool still = true;
  // Rotating: 60 deg/s at 10 rpm.
  for (double t = 0.0; t < 19.95; t += 0.5) {
    const Attitude a = m.truth_at(t, &station, &still);
    EXPECT_EQ(station, 0u);
    EXPECT_FALSE(still) << t;
    EXPECT_NEAR(angle_diff(a.toolface_deg, 60.0 * t), 0.0, 1e-9) << t;
  }
  // Still from 20 s: frozen where rotation stopped, 1200 deg = 120 deg.
  for (double t = 20.0; t < 34.95; t += 0.5) {
    const Attitude a = m.truth_at(t, &station, &still);
    EXPECT_EQ(station, 0u);
    EXPECT_TRUE(still) << t;
    EXPECT_NEAR(a.toolface_deg, 120.0, 1e-9) << t;
    EXPECT_EQ(a.inclination_deg, 90.0);
    EXPECT_EQ(a.azimuth_deg, 30.0);
  }
  // The next station rotates again from the start toolface.
  Attitude a = m.truth_at(35.0, &station, &still);
  EXPECT_EQ(station, 1u);
  EXPECT_FALSE(still);
  EXPECT_NEAR(a.toolface_deg, 0.0, 1e-9);
  a = m.truth_at(54.9, &station, &still);
  EXPECT_FALSE(still);
  a = m.truth_at(55.0, &station, &still);
  EXPECT_TRUE(still);
  EXPECT_NEAR(a.toolface_deg, 120.0, 1e-9);
  // The last station, held past its duration, stays still.
  a = m.truth_at(500.0, &station, &still);
  EXPECT_EQ(station, 1u);
  EXPECT_TRUE(still);
  EXPECT_NEAR(a.toolface_deg, 120.0, 1e-9);
  // The out-parameters are optional.
  EXPECT_NEAR(m.truth_at(25.0).toolface_deg, 120.0, 1e-9);
}

TEST(ToolModelStill, SamplesWhileStillKeepTheirNoiseAndSayTheyAreStill) {
  ToolModel m(two_stations());
  const ToolModelConfig& c = m.config();
  const SensorReadings truth = ideal_readings({90.0, 30.0, 120.0}, c.field, c.interference, c.gravity);
  Eigen::Vector3d sum_g = Eigen::Vector3d::Zero(), sum_h = Eigen::Vector3d::Zero();
  int differing = 0;
  SimSample previous = m.sample(20.0);
  const int n = 140;
  for (int i = 0; i < n; ++i) {
    const SimSample s = m.sample(20.0 + 0.1 * i);
    EXPECT_TRUE(s.still);
    EXPECT_NEAR(s.truth.toolface_deg, 120.0, 1e-9);
    if (s.g != previous.g || s.h != previous.h) ++differing;
    for (int k = 0; k < 3; ++k) {
      sum_g[k] += s.g[static_cast<std::size_t>(k)] / c.counts_per_g;
      sum_h[k] += s.h[static_cast<std::size_t>(k)] / c.counts_per_nt;
    }
    previous = s;
  }
  EXPECT_GT(differing, n - 3);  // 8 counts of noise per axis: successive samples differ
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(sum_g[k] / n, truth.g[k], 4.0 * c.gravity_noise_g / std::sqrt(n));
    EXPECT_NEAR(sum_h[k] / n, truth.h[k], 4.0 * c.field_noise_nt / std::sqrt(n));
  }
  EXPECT_FALSE(m.sample(10.0).still);
}

TEST(ToolModelStill, SteppedToolfaceFreezesAtTheStepItHadReached) {
  ToolModelConfig c = two_stations(0.0);
  c.step_deg = 30.0;
  c.step_dwell_s = 0.5;
  c.stations = {{90.0, 30.0, 10.0, 4.0}};
  const ToolModel m(c);
  bool still = true;
  EXPECT_NEAR(m.truth_at(5.9, nullptr, &still).toolface_deg, 330.0, 1e-9);  // step 11
  EXPECT_FALSE(still);
  EXPECT_NEAR(m.truth_at(6.0, nullptr, &still).toolface_deg, 0.0, 1e-9);  // step 12 = 360
  EXPECT_TRUE(still);
  EXPECT_NEAR(m.truth_at(9.99, nullptr, &still).toolface_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.truth_at(60.0, nullptr, &still).toolface_deg, 0.0, 1e-9);
  EXPECT_TRUE(still);
}

TEST(ToolModelStill, AStationHeldForeverHasNoStillPeriod) {
  ToolModelConfig c;
  c.stations = {{90.0, 30.0, 0.0, 15.0}};
  const ToolModel m(c);
  bool still = true;
  EXPECT_NEAR(m.truth_at(1000.5, nullptr, &still).toolface_deg, wrap_360(60.0 * 1000.5), 1e-6);
  EXPECT_FALSE(still);
}

TEST(ToolModelStill, StillForTheWholeStationIsAllowed) {
  ToolModelConfig c;
  c.stations = {{90.0, 30.0, 10.0, 10.0}, {60.0, 30.0, 0.0, 0.0}};
  c.start_toolface_deg = 45.0;
  const ToolModel m(c);
  bool still = false;
  EXPECT_NEAR(m.truth_at(0.0, nullptr, &still).toolface_deg, 45.0, 1e-9);
  EXPECT_TRUE(still);
  EXPECT_NEAR(m.truth_at(9.9, nullptr, &still).toolface_deg, 45.0, 1e-9);
  EXPECT_FALSE((m.truth_at(10.5, nullptr, &still), still));
}

TEST(ToolModelStill, ValidationRejectsABadStillTime) {
  ToolModelConfig c;
  c.stations = {{90.0, 30.0, 35.0, -1.0}};
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.stations = {{90.0, 30.0, 35.0, 35.5}};
  try {
    c.validate();
    ADD_FAILURE() << "still time longer than the station accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("still"), std::string::npos) << e.what();
  }
  c.stations = {{90.0, 30.0, 35.0, std::nan("")}};
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(ToolModel{c}, std::invalid_argument);
}

TEST(Scenarios, WellIsTheMultiStationStationsRotatedThenStill) {
  const ToolModelConfig multi = scenario("multi-station");
  const ToolModelConfig well = scenario("well");
  ASSERT_EQ(well.stations.size(), multi.stations.size());
  for (std::size_t i = 0; i < well.stations.size(); ++i) {
    EXPECT_EQ(well.stations[i].inclination_deg, multi.stations[i].inclination_deg);
    EXPECT_EQ(well.stations[i].azimuth_deg, multi.stations[i].azimuth_deg);
    EXPECT_EQ(well.stations[i].duration_s, 35.0);
    EXPECT_EQ(well.stations[i].still_s, 15.0);
  }
  EXPECT_EQ(well.rpm, multi.rpm);
  EXPECT_EQ(well.interference.bias, multi.interference.bias);
  EXPECT_NO_THROW(well.validate());
}

TEST(Scenarios, MultiStationIsUnchanged) {
  const ToolModelConfig multi = scenario("multi-station");
  ASSERT_EQ(multi.stations.size(), 6u);
  for (std::size_t i = 0; i < multi.stations.size(); ++i) {
    EXPECT_EQ(multi.stations[i].duration_s, i + 1 < multi.stations.size() ? 30.0 : 0.0);
    EXPECT_EQ(multi.stations[i].still_s, 0.0);
  }
  for (const char* name : {"demo", "paper-exp2"})
    for (const SimStation& s : scenario(name).stations) EXPECT_EQ(s.still_s, 0.0) << name;
}

TEST(Scenarios, WellIsListedAndNamedInTheUnknownScenarioMessage) {
  const std::vector<std::string> names = scenario_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "well"), names.end());
  for (const std::string& n : names) EXPECT_NO_THROW(scenario(n)) << n;
  try {
    scenario("nosuch");
    ADD_FAILURE() << "unknown scenario accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("multi-station, well"), std::string::npos) << e.what();
  }
}

// The well as mwdd sees it: counts to g and nT at 10 Hz, through the station
// detector with its defaults. One still survey per station, 10 s after the
// rotation stopped, averaging to the frozen attitude's readings.
TEST(WellThroughTheDetector, GivesOneStillSurveyPerStationAtTheRightTime) {
  ToolModel m(scenario("well"));
  const ToolModelConfig& c = m.config();
  StationDetector d(StillConfig{});
  struct Found {
    double t_s;
    AveragedFrame survey;
  };
  std::vector<Found> surveys;
  const double rate_hz = 10.0;
  for (int k = 0; k < static_cast<int>(300.0 * rate_hz); ++k) {
    const double t = k / rate_hz;
    const SimSample s = m.sample(t);
    Frame f;
    f.mono_ns = static_cast<std::int64_t>(k) * 100'000'000;
    f.utc_ns = f.mono_ns;
    for (int i = 0; i < 3; ++i) {
      f.g[i] = s.g[static_cast<std::size_t>(i)] / c.counts_per_g;
      f.h[i] = s.h[static_cast<std::size_t>(i)] / c.counts_per_nt;
    }
    const StationEvent e = d.update(f, compute_survey(f.g, f.h));
    ASSERT_NE(e, StationEvent::command_ready);
    if (e == StationEvent::survey_ready) surveys.push_back({t, d.last()});
  }
  ASSERT_EQ(surveys.size(), c.stations.size());
  for (std::size_t i = 0; i < surveys.size(); ++i) {
    const SimStation& st = c.stations[i];
    const double station_start = 35.0 * static_cast<double>(i);
    const double still_start = station_start + st.duration_s - st.still_s;
    EXPECT_GE(surveys[i].t_s, still_start + 10.0 - 1e-9) << "station " << i;
    EXPECT_LE(surveys[i].t_s, still_start + 10.0 + 0.1 + 1e-9) << "station " << i;
    const AveragedFrame& a = surveys[i].survey;
    const Attitude truth = m.truth_at(still_start);
    const SensorReadings r = ideal_readings(truth, c.field, c.interference, c.gravity);
    // Noise over sqrt(N), plus a little for the counts' rounding.
    const double n = a.frames;
    EXPECT_GE(a.frames, 100u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.g[k], r.g[k], 4.0 * c.gravity_noise_g / std::sqrt(n) + 0.5 / c.counts_per_g) << i;
      EXPECT_NEAR(a.h[k], r.h[k], 4.0 * c.field_noise_nt / std::sqrt(n) + 0.5 / c.counts_per_nt) << i;
    }
    const Survey sv = compute_survey(a.g, a.h);
    EXPECT_NEAR(sv.inclination_deg, st.inclination_deg, 0.05) << "station " << i;
  }
}

}  // namespace
}  // namespace mwd::sim
