// The vector tracker against sweeps of known truth: a tool with a known
// hard-iron bias in a known field, rotated at known stations. It must find
// the bias, keep one sweep per station up to its limit, refuse weak and
// failed solves without losing the solution in force, and restore.
#include "core/vector_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/angles.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

const EarthField kField{50000.0, 60.0};
const Eigen::Vector3d kBias(4000.0, 6200.0, 2000.0);

struct Station {
  double inclination_deg;
  double azimuth_deg;
};

VectorSweep sweep_at(test::SyntheticTool& tool, Station s, int frames = 360) {
  test::SyntheticStation st;
  st.inclination_deg = s.inclination_deg;
  st.azimuth_deg = s.azimuth_deg;
  st.field = kField;
  st.interference.bias = kBias;
  st.gravity_noise = 0.0005;
  st.field_noise = 20.0;
  VectorSweep sweep;
  for (const Frame& f : tool.rotation(st, frames, 0.37)) sweep.frames.push_back({f.g, f.h});
  return sweep;
}

// The raw azimuth the tracker is told (it only compares stations by it).
VectorEvent add(VectorTracker& t, test::SyntheticTool& tool, Station s, std::int64_t utc_ns = 1) {
  return t.add_sweep(sweep_at(tool, s), s.inclination_deg, s.azimuth_deg, utc_ns);
}

TEST(VectorTracker, OneGoodSweepFindsTheBiasAndTheStationAzimuth) {
  test::SyntheticTool tool(1);
  VectorTracker t(VectorTrackerConfig{}, kField);
  EXPECT_FALSE(t.solution().valid);
  ASSERT_EQ(add(t, tool, {90.0, 30.0}, 1234), VectorEvent::installed) << t.last_reason();
  const VectorSolution& s = t.solution();
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.id, 1u);
  EXPECT_EQ(s.stations, 1);
  EXPECT_EQ(s.utc_ns, 1234);
  EXPECT_LT((s.bias - kBias).cwiseAbs().maxCoeff(), 50.0);
  EXPECT_NEAR(angle_diff(t.last_station_azimuth_deg(), 30.0), 0.0, 0.1);
  EXPECT_GT(t.last_station_azimuth_sigma_deg(), 0.0);
  EXPECT_TRUE(t.last_reason().empty());
}

TEST(VectorTracker, ASweepAtAKeptStationReplacesItOthersAddUpToTheLimit) {
  test::SyntheticTool tool(2);
  VectorTrackerConfig c;
  c.max_stations = 3;
  VectorTracker t(c, kField);
  ASSERT_EQ(add(t, tool, {90.0, 30.0}), VectorEvent::installed);
  ASSERT_EQ(add(t, tool, {90.5, 32.0}), VectorEvent::installed);  // same station (2 deg, 5 deg)
  EXPECT_EQ(t.stations_kept(), 1u);
  ASSERT_EQ(add(t, tool, {60.0, 75.0}), VectorEvent::installed);
  ASSERT_EQ(add(t, tool, {30.0, 200.0}), VectorEvent::installed);
  EXPECT_EQ(t.stations_kept(), 3u);
  EXPECT_EQ(t.solution().stations, 3);
  ASSERT_EQ(add(t, tool, {120.0, 150.0}), VectorEvent::installed);
  EXPECT_EQ(t.stations_kept(), 3u) << "the oldest goes";
  EXPECT_EQ(t.solution().id, 5u) << "one id per installed solution";
  EXPECT_LT((t.solution().bias - kBias).cwiseAbs().maxCoeff(), 30.0);
}

// Horizontal east-west, alone: the axial bias is not observable. The solve is
// weak and not used; the solution in force stays.
TEST(VectorTracker, AWeakSolveIsNotUsedAndTheSolutionInForceStays) {
  test::SyntheticTool tool(3);
  VectorTrackerConfig c;
  c.max_stations = 1;  // the weak station is solved alone
  VectorTracker t(c, kField);
  ASSERT_EQ(add(t, tool, {90.0, 30.0}), VectorEvent::installed);
  const VectorSolution before = t.solution();
  EXPECT_EQ(add(t, tool, {90.0, 90.0}), VectorEvent::weak);
  EXPECT_FALSE(t.last_reason().empty());
  EXPECT_NE(t.last_reason().find("weak"), std::string::npos) << t.last_reason();
  EXPECT_TRUE(std::isnan(t.last_station_azimuth_deg()));
  EXPECT_EQ(t.solution().id, before.id);
  EXPECT_EQ(t.solution().bias, before.bias);
}

// Joined with a good station, the same east-west sweep is carried.
TEST(VectorTracker, AStationInTheNoGoZoneIsCarriedByTheOthers) {
  test::SyntheticTool tool(4);
  VectorTracker t(VectorTrackerConfig{}, kField);
  ASSERT_EQ(add(t, tool, {60.0, 30.0}), VectorEvent::installed);
  EXPECT_EQ(add(t, tool, {90.0, 90.0}), VectorEvent::installed) << t.last_reason();
  EXPECT_LT((t.solution().bias - kBias).cwiseAbs().maxCoeff(), 50.0);
  EXPECT_NEAR(angle_diff(t.last_station_azimuth_deg(), 90.0), 0.0, 0.2);
}

TEST(VectorTracker, AFailedSolveIsNotKeptAndDoesNotPoisonTheNext) {
  test::SyntheticTool tool(5);
  VectorTracker t(VectorTrackerConfig{}, kField);
  ASSERT_EQ(add(t, tool, {90.0, 30.0}), VectorEvent::installed);
  VectorSweep broken = sweep_at(tool, {45.0, 300.0});
  broken.frames[10].g = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  EXPECT_EQ(t.add_sweep(broken, 45.0, 300.0, 2), VectorEvent::failed);
  EXPECT_NE(t.last_reason().find("not solved"), std::string::npos) << t.last_reason();
  EXPECT_EQ(t.stations_kept(), 1u);
  EXPECT_EQ(t.solution().id, 1u);
  EXPECT_EQ(add(t, tool, {45.0, 300.0}), VectorEvent::installed);
  EXPECT_EQ(t.stations_kept(), 2u);
}

TEST(VectorTracker, RestoresAValidSolutionAndNumbersOnFromIt) {
  test::SyntheticTool tool(6);
  VectorTracker t(VectorTrackerConfig{}, kField);
  t.restore(VectorSolution{});  // not valid: ignored
  EXPECT_FALSE(t.solution().valid);
  VectorSolution saved;
  saved.valid = true;
  saved.id = 41;
  saved.bias = kBias;
  saved.stations = 2;
  t.restore(saved);
  EXPECT_TRUE(t.solution().valid);
  EXPECT_EQ(t.solution().id, 41u);
  EXPECT_EQ(t.solution().bias, kBias);
  ASSERT_EQ(add(t, tool, {90.0, 30.0}), VectorEvent::installed);
  EXPECT_EQ(t.solution().id, 42u);
}

TEST(VectorTracker, RefusesABadConfigurationOrReferenceField) {
  VectorTrackerConfig c;
  EXPECT_FALSE(c.check());
  c.max_stations = 0;
  ASSERT_TRUE(c.check());
  EXPECT_EQ(c.check()->setting, Setting::vector_max_stations);
  EXPECT_THROW(VectorTracker(c, kField), std::invalid_argument);
  c = {};
  c.limits.max_azimuth_sigma_deg = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(c.check());
  EXPECT_EQ(c.check()->setting, Setting::vector_max_azimuth_sigma_deg);
  EXPECT_THROW(VectorTracker(VectorTrackerConfig{}, EarthField{0.0, 60.0}), std::invalid_argument);
  EXPECT_THROW(VectorTracker(VectorTrackerConfig{}, EarthField{50000.0, 90.0}), std::invalid_argument);
}

}  // namespace
}  // namespace mwd
