#include "core/station_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "tests/core/station_test_tool.hpp"

namespace mwd {
namespace {

using test::feed;
using test::StationTestTool;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Event {
  int frame = 0;     // index since the start of the run
  double t_s = 0.0;  // time of that frame
  StationEvent kind = StationEvent::none;
  AveragedFrame survey;
};

// Feeds frames_n frames whose attitude is attitude(t) and returns the events.
std::vector<Event> run(StationDetector& d, StationTestTool& tool, int frames_n,
                       const std::function<Attitude(double)>& attitude, int first_index = 0) {
  std::vector<Event> events;
  for (int i = 0; i < frames_n; ++i) {
    const double t = tool.t_s();
    const StationEvent e = feed(d, tool.next(attitude(t)));
    if (e != StationEvent::none) events.push_back({first_index + i, t, e, d.last()});
  }
  return events;
}

std::function<Attitude(double)> rotating(double inc, double az, double rpm, double start_tf = 0.0) {
  return [=](double t) { return Attitude{inc, az, wrap_360(start_tf + 6.0 * rpm * t)}; };
}
std::function<Attitude(double)> fixed(double inc, double az, double tf) {
  return [=](double) { return Attitude{inc, az, tf}; };
}

// |mean - truth| per axis within four sigmas of the mean of n noisy frames.
void expect_mean_near(const Eigen::Vector3d& mean, const Eigen::Vector3d& truth, double sigma, std::uint32_t n) {
  const double tol = 4.0 * sigma / std::sqrt(static_cast<double>(n));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mean[i], truth[i], tol) << "axis " << i << ", " << n << " frames";
}

// ---- rotation never surveys ------------------------------------------------

struct RotationCase {
  double rate_hz;
  double inclination_deg;
  double rpm;
};

class RotatingTool : public ::testing::TestWithParam<RotationCase> {};

TEST_P(RotatingTool, NeverGivesAStillSurvey) {
  const RotationCase c = GetParam();
  StationDetector d(StillConfig{});
  StationTestTool tool(c.rate_hz, 7);
  const int n = static_cast<int>(60.0 * c.rate_hz);  // a minute
  const std::vector<Event> events = run(d, tool, n, rotating(c.inclination_deg, 120.0, c.rpm));
  EXPECT_TRUE(events.empty()) << "first event at " << (events.empty() ? 0.0 : events.front().t_s) << " s";
  EXPECT_LT(d.still_seconds(), 2.0);
}

INSTANTIATE_TEST_SUITE_P(RatesInclinationsAndSpeeds, RotatingTool,
                         ::testing::Values(RotationCase{1.0, 90.0, 10.0}, RotationCase{10.0, 90.0, 10.0},
                                           RotationCase{100.0, 90.0, 10.0}, RotationCase{1000.0, 90.0, 10.0},
                                           RotationCase{10.0, 30.0, 1.0},  // slow: 0.6 deg a frame
                                           RotationCase{10.0, 3.0, 10.0},  // near vertical: magnetic toolface
                                           RotationCase{100.0, 3.0, 1.0},  // near vertical, slow: 0.06 deg a frame
                                           RotationCase{1000.0, 45.0, 60.0}),
                         [](const ::testing::TestParamInfo<RotationCase>& p) {
                           return std::to_string(static_cast<int>(p.param.rate_hz)) + "Hz_I" +
                                  std::to_string(static_cast<int>(p.param.inclination_deg)) + "_" +
                                  std::to_string(static_cast<int>(p.param.rpm)) + "rpm";
                         });

// ---- rotation stops --------------------------------------------------------

struct StopCase {
  double rate_hz;
  double inclination_deg;
};

class RotationStops : public ::testing::TestWithParam<StopCase> {};

TEST_P(RotationStops, GivesOneSurveyAfterTheStillTimeWithTheTrueMeans) {
  const StopCase c = GetParam();
  const StillConfig cfg;
  StationDetector d(cfg);
  StationTestTool tool(c.rate_hz, 11);
  const double az = 75.0;
  const double rpm = 10.0;
  const int rotating_frames = static_cast<int>(30.0 * c.rate_hz);
  EXPECT_TRUE(run(d, tool, rotating_frames, rotating(c.inclination_deg, az, rpm)).empty());
  // Rotation stops: the first still frame is the next one, toolface frozen
  // where rotation left it.
  const double stop_tf = wrap_360(6.0 * rpm * tool.t_s());
  const Attitude still{c.inclination_deg, az, stop_tf};
  const std::int64_t first_still_ns = tool.mono_ns();
  const int still_frames = static_cast<int>(60.0 * c.rate_hz);
  const std::vector<Event> events =
      run(d, tool, still_frames, fixed(still.inclination_deg, az, stop_tf), rotating_frames);

  ASSERT_EQ(events.size(), 1u);
  const Event& e = events.front();
  EXPECT_EQ(e.kind, StationEvent::survey_ready);
  // Exactly the still time after the first still frame, within one frame.
  const int expected = rotating_frames + static_cast<int>(std::lround(cfg.still_time_s * c.rate_hz));
  EXPECT_GE(e.frame, expected);
  EXPECT_LE(e.frame, expected + 1);

  const AveragedFrame& s = e.survey;
  EXPECT_EQ(s.trigger, SurveyTrigger::still);
  EXPECT_TRUE(std::isnan(s.md_m));
  EXPECT_EQ(s.first_mono_ns, first_still_ns);
  EXPECT_GE(s.last_mono_ns - s.first_mono_ns, static_cast<std::int64_t>(cfg.still_time_s * 1e9));
  EXPECT_EQ(s.first_utc_ns, s.first_mono_ns + StationTestTool::kUtcOffsetNs);
  EXPECT_EQ(s.last_utc_ns, s.last_mono_ns + StationTestTool::kUtcOffsetNs);
  EXPECT_EQ(s.frames, static_cast<std::uint32_t>((s.last_mono_ns - s.first_mono_ns) / tool.dt_ns() + 1));
  const SensorReadings truth = tool.truth(still);
  expect_mean_near(s.g, truth.g, StationTestTool::kGravityNoiseG, s.frames);
  expect_mean_near(s.h, truth.h, StationTestTool::kFieldNoiseNt, s.frames);
  EXPECT_TRUE(d.surveyed());
}

INSTANTIATE_TEST_SUITE_P(RatesAndInclinations, RotationStops,
                         ::testing::Values(StopCase{1.0, 90.0}, StopCase{10.0, 90.0}, StopCase{100.0, 90.0},
                                           StopCase{10.0, 30.0}, StopCase{100.0, 30.0}, StopCase{10.0, 3.0},
                                           StopCase{10.0, 150.0}),
                         [](const ::testing::TestParamInfo<StopCase>& p) {
                           return std::to_string(static_cast<int>(p.param.rate_hz)) + "Hz_I" +
                                  std::to_string(static_cast<int>(p.param.inclination_deg));
                         });

TEST(StationDetector, StillForLongGivesOnlyOneSurvey) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 3);
  const std::vector<Event> events = run(d, tool, 10 * 60 * 10, fixed(45.0, 200.0, 123.0));  // ten minutes
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events.front().t_s, 10.0, 1e-9);
  EXPECT_EQ(events.front().survey.frames, 101u);
  EXPECT_NEAR(d.still_seconds(), 599.9, 1e-6);
}

TEST(StationDetector, RotatingAgainAndStoppingGivesASecondSurvey) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 5);
  int index = 0;
  auto segment = [&](int n, const std::function<Attitude(double)>& a) {
    std::vector<Event> e = run(d, tool, n, a, index);
    index += n;
    return e;
  };
  EXPECT_TRUE(segment(200, rotating(60.0, 30.0, 10.0)).empty());
  const std::vector<Event> first = segment(200, fixed(60.0, 30.0, 40.0));
  EXPECT_TRUE(segment(200, rotating(60.0, 30.0, 10.0, 40.0)).empty());
  const std::vector<Event> second = segment(200, fixed(60.0, 30.0, 250.0));
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first.front().frame, 300);
  EXPECT_EQ(second.front().frame, 700);
  const SensorReadings truth = tool.truth({60.0, 30.0, 250.0});
  expect_mean_near(second.front().survey.g, truth.g, StationTestTool::kGravityNoiseG, second.front().survey.frames);
  expect_mean_near(second.front().survey.h, truth.h, StationTestTool::kFieldNoiseNt, second.front().survey.frames);
}

// ---- gravity moving --------------------------------------------------------

TEST(StationDetector, TrippingThroughABuildGivesNoSurvey) {
  // Pipe tripped at 1 m/s through a 3 deg / 30 m build: inclination changes
  // 0.1 deg/s, toolface does not. The g axes move 0.0015 g/s.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 13);
  const auto tripping = [](double t) { return Attitude{30.0 + 0.1 * t, 140.0, 80.0}; };
  EXPECT_TRUE(run(d, tool, 1200, tripping).empty());
}

TEST(StationDetector, AxialAccelerationOfThePipeGivesNoSurvey) {
  // Picking up and slacking off: the tool axis sees +-0.01 g (0.1 m/s^2) of
  // acceleration over an 8 s cycle, nothing else moves.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 17);
  for (int i = 0; i < 1200; ++i) {
    const double t = tool.t_s();
    const Eigen::Vector3d axial(0.0, 0.0, 0.01 * std::sin(2.0 * std::numbers::pi * t / 8.0));
    EXPECT_EQ(feed(d, tool.next({30.0, 140.0, 80.0}, 1.0, axial)), StationEvent::none) << "t " << t;
  }
}

TEST(StationDetector, GravityMagnitudeChangeAloneRestartsStillness) {
  // |g| stepping by 0.004 g every 4 s, direction unchanged: the axes move at
  // most 0.0035 g (under their limit), only the |g| check sees it.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 19);
  for (int i = 0; i < 1200; ++i) {
    const double gravity = (i / 40) % 2 == 0 ? 1.0 : 1.004;
    EXPECT_EQ(feed(d, tool.next({30.0, 140.0, 80.0}, gravity)), StationEvent::none) << "frame " << i;
  }
}

TEST(StationDetector, SmallToolfaceTurnAtHighInclinationIsMovement) {
  // 1 deg of toolface (under the toolface limit) at I 90 swings gy by 0.017 g.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 23);
  for (int i = 0; i < 1200; ++i) {
    const double tf = (i / 60) % 2 == 0 ? 100.0 : 101.0;
    EXPECT_EQ(feed(d, tool.next({90.0, 10.0, tf})), StationEvent::none) << "frame " << i;
  }
}

// ---- toolface wrap-around and kind ------------------------------------------

TEST(StationDetector, StillAcrossToolfaceZeroCountsAsStill) {
  // I 10: gravity toolface noise of 0.17 deg straddles 0/360.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 29);
  int low = 0, high = 0;
  std::vector<Event> events;
  for (int i = 0; i < 200; ++i) {
    const Frame f = tool.next({10.0, 60.0, 0.0});
    const Survey s = compute_survey(f.g, f.h);
    ASSERT_EQ(s.toolface_kind, ToolfaceKind::gravity);
    (s.toolface_deg < 180.0 ? low : high) += 1;
    if (d.update(f, s) != StationEvent::none) events.push_back({i, 0.0, StationEvent::survey_ready, d.last()});
  }
  EXPECT_GT(low, 20);
  EXPECT_GT(high, 20);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events.front().frame, 100);
}

TEST(StationDetector, StillNearVerticalAcrossMagneticToolfaceZeroCountsAsStill) {
  // I 2: toolface is the magnetic one. Find the gravity toolface that puts
  // the magnetic toolface at 0 (not a constant offset: the tool-fixed bias
  // does not turn with the tool), then jitter toolface by +-1 deg around it
  // (the tool shaking in the slips): still, and straddling 0/360.
  StationTestTool tool(10.0, 31);
  double tf0 = 0.0;
  for (int k = 0; k < 8; ++k) {
    const SensorReadings r = tool.truth({2.0, 100.0, tf0});
    tf0 = wrap_360(tf0 - wrap_180(compute_survey(r.g, r.h).magnetic_toolface_deg));
  }
  {
    const SensorReadings r = tool.truth({2.0, 100.0, tf0});
    ASSERT_NEAR(wrap_180(compute_survey(r.g, r.h).magnetic_toolface_deg), 0.0, 1e-6);
  }
  StationDetector d(StillConfig{});
  int low = 0, high = 0;
  int surveys = 0;
  for (int i = 0; i < 200; ++i) {
    const Frame f = tool.next({2.0, 100.0, wrap_360(tf0 + (i % 2 == 0 ? 1.0 : -1.0))});
    const Survey s = compute_survey(f.g, f.h);
    ASSERT_EQ(s.toolface_kind, ToolfaceKind::magnetic);
    (s.toolface_deg < 180.0 ? low : high) += 1;
    if (d.update(f, s) == StationEvent::survey_ready) {
      ++surveys;
      EXPECT_EQ(i, 100);
    }
  }
  EXPECT_GT(low, 50);
  EXPECT_GT(high, 50);
  EXPECT_EQ(surveys, 1);
}

TEST(StationDetector, ToolfaceKindFlippingAtTheSwitchInclinationStaysStill) {
  // At I 5 the reported toolface flips between gravity and magnetic with the
  // noise; at azimuth 90 they differ by about 90 deg. Still all the same.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 37);
  int gravity_kind = 0, magnetic_kind = 0, surveys = 0;
  for (int i = 0; i < 200; ++i) {
    const Frame f = tool.next({5.0, 90.0, 45.0});
    const Survey s = compute_survey(f.g, f.h);
    (s.toolface_kind == ToolfaceKind::gravity ? gravity_kind : magnetic_kind) += 1;
    if (d.update(f, s) == StationEvent::survey_ready) {
      ++surveys;
      EXPECT_EQ(i, 100);
    }
  }
  EXPECT_GT(gravity_kind, 20);
  EXPECT_GT(magnetic_kind, 20);
  EXPECT_EQ(surveys, 1);
}

// ---- command surveys ---------------------------------------------------------

TEST(StationDetector, CommandWhileRotatingIsReadyOnTheNextFrameWithTheWindowAndDepth) {
  const StillConfig cfg;
  StationDetector d(cfg);
  StationTestTool tool(10.0, 41);
  const auto attitude = rotating(90.0, 30.0, 10.0);
  EXPECT_TRUE(run(d, tool, 200, attitude).empty());
  d.request_survey(1234.5);
  EXPECT_TRUE(d.command_pending());
  const double t_completing = tool.t_s();
  const StationEvent e = feed(d, tool.next(attitude(t_completing)));
  EXPECT_EQ(e, StationEvent::command_ready);
  EXPECT_FALSE(d.command_pending());
  const AveragedFrame& s = d.last();
  EXPECT_EQ(s.trigger, SurveyTrigger::command);
  EXPECT_EQ(s.md_m, 1234.5);
  EXPECT_EQ(s.frames, 20u);  // 2 s at 10 Hz, ending with the completing frame
  EXPECT_EQ(s.last_mono_ns, tool.mono_ns() - tool.dt_ns());
  EXPECT_EQ(s.first_mono_ns, s.last_mono_ns - 19 * tool.dt_ns());
  EXPECT_EQ(s.first_utc_ns, s.first_mono_ns + StationTestTool::kUtcOffsetNs);
  // The mean of the noiseless readings of those 20 frames.
  Eigen::Vector3d g = Eigen::Vector3d::Zero(), h = Eigen::Vector3d::Zero();
  for (int k = 0; k < 20; ++k) {
    const SensorReadings r = tool.truth(attitude(t_completing - 0.1 * k));
    g += r.g / 20.0;
    h += r.h / 20.0;
  }
  expect_mean_near(s.g, g, StationTestTool::kGravityNoiseG, s.frames);
  expect_mean_near(s.h, h, StationTestTool::kFieldNoiseNt, s.frames);
  // Consumed: nothing more while rotating, and the depth was used once.
  EXPECT_TRUE(run(d, tool, 50, attitude).empty());
  d.request_survey();
  EXPECT_EQ(feed(d, tool.next(attitude(tool.t_s()))), StationEvent::command_ready);
  EXPECT_TRUE(std::isnan(d.last().md_m));
}

TEST(StationDetector, CommandOnTheFirstFrameAveragesThatFrame) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 43);
  d.request_survey(10.0);
  const Frame f = tool.next({45.0, 45.0, 45.0});
  EXPECT_EQ(feed(d, f), StationEvent::command_ready);
  EXPECT_EQ(d.last().frames, 1u);
  EXPECT_EQ(d.last().g, f.g);
  EXPECT_EQ(d.last().h, f.h);
  EXPECT_EQ(d.last().first_mono_ns, f.mono_ns);
  EXPECT_EQ(d.last().last_mono_ns, f.mono_ns);
}

TEST(StationDetector, CommandWaitsForAGoodFrameAndSkipsBadOnes) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 47);
  EXPECT_TRUE(run(d, tool, 5, fixed(45.0, 45.0, 45.0)).empty());
  d.request_survey(77.0);
  Frame bad = tool.next({45.0, 45.0, 45.0});
  bad.g.x() = kNaN;
  EXPECT_EQ(feed(d, bad), StationEvent::none);
  EXPECT_TRUE(d.command_pending());
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().frames, 6u);  // five before, the completing one; not the bad one
  EXPECT_TRUE(d.last().g.allFinite());
  EXPECT_EQ(d.last().md_m, 77.0);
}

TEST(StationDetector, CommandWhenAStillSurveyFallsDueComesFirstThenTheStillOne) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 53);
  EXPECT_TRUE(run(d, tool, 100, fixed(45.0, 45.0, 45.0)).empty());  // 9.9 s still
  d.request_survey(500.0);
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().frames, 20u);
  EXPECT_EQ(d.last().md_m, 500.0);
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::survey_ready);
  EXPECT_EQ(d.last().frames, 102u);
  EXPECT_TRUE(std::isnan(d.last().md_m));  // the depth went with the command survey
  EXPECT_TRUE(run(d, tool, 300, fixed(45.0, 45.0, 45.0)).empty());
}

TEST(StationDetector, CommandWindowIsTheNewestFramesWhenFramesComeFasterThanTheMaxRate) {
  StationDetector d(StillConfig{}, 10.0);
  EXPECT_EQ(d.command_capacity(), 21u);
  StationTestTool tool(100.0, 59);
  EXPECT_TRUE(run(d, tool, 500, rotating(45.0, 45.0, 10.0)).empty());
  d.request_survey();
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().frames, 21u);
  EXPECT_EQ(d.last().last_mono_ns - d.last().first_mono_ns, 20 * tool.dt_ns());
}

// ---- resets: bad frames, gaps, time going back -----------------------------------

TEST(StationDetector, BadFrameRestartsTheStillTime) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 61);
  EXPECT_TRUE(run(d, tool, 80, fixed(45.0, 45.0, 45.0)).empty());  // 8 s still
  Frame bad = tool.next({45.0, 45.0, 45.0});
  bad.h.setZero();  // a dead fluxgate frame
  EXPECT_EQ(feed(d, bad), StationEvent::none);
  EXPECT_EQ(d.still_seconds(), 0.0);
  const std::vector<Event> events = run(d, tool, 200, fixed(45.0, 45.0, 45.0), 81);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events.front().frame, 81 + 100);  // still time counted from the first good frame after
  EXPECT_EQ(events.front().survey.frames, 101u);
}

TEST(StationDetector, BadFrameAfterASurveyReArms) {
  // The detector cannot vouch for the tool during a frame it could not read.
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 67);
  EXPECT_EQ(run(d, tool, 150, fixed(45.0, 45.0, 45.0)).size(), 1u);
  Frame bad = tool.next({45.0, 45.0, 45.0});
  bad.g.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(feed(d, bad), StationEvent::none);
  EXPECT_FALSE(d.surveyed());
  EXPECT_EQ(run(d, tool, 150, fixed(45.0, 45.0, 45.0)).size(), 1u);
}

TEST(StationDetector, GapOfTheStillTimeRestartsStillnessAShorterOneDoesNot) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 71);
  EXPECT_TRUE(run(d, tool, 20, fixed(45.0, 45.0, 45.0)).empty());
  tool.skip(10.0);  // link down for 10 s
  std::vector<Event> events = run(d, tool, 99, fixed(45.0, 45.0, 45.0));
  EXPECT_TRUE(events.empty());
  events = run(d, tool, 5, fixed(45.0, 45.0, 45.0));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events.front().frame, 1);  // the still time after the first frame after the gap

  StationDetector d2(StillConfig{});
  StationTestTool tool2(10.0, 73);
  EXPECT_TRUE(run(d2, tool2, 20, fixed(45.0, 45.0, 45.0)).empty());
  tool2.skip(3.0);
  events = run(d2, tool2, 100, fixed(45.0, 45.0, 45.0));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events.front().frame, 50);  // 10 s after the first frame, gap included
  EXPECT_EQ(events.front().survey.frames, 71u);
}

TEST(StationDetector, TimeGoingBackRestartsStillnessAndEmptiesTheCommandWindow) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 79);
  EXPECT_TRUE(run(d, tool, 95, fixed(45.0, 45.0, 45.0)).empty());
  tool.set_mono_ns(StationTestTool::kStartMonoNs);  // the link restarted with a new time base
  EXPECT_TRUE(run(d, tool, 99, fixed(45.0, 45.0, 45.0)).empty());
  d.request_survey();
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().frames, 20u);
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 45.0})), StationEvent::survey_ready);
  EXPECT_EQ(d.last().frames, 101u);
}

// ---- depth -------------------------------------------------------------------------

TEST(StationDetector, DepthIsNaNUnlessGivenAndAppliesToTheNextSurveyOnly) {
  StationDetector d(StillConfig{});
  StationTestTool tool(10.0, 83);
  auto still_then_move = [&](double tf) {
    std::vector<Event> e = run(d, tool, 110, fixed(45.0, 45.0, tf));
    EXPECT_TRUE(run(d, tool, 10, rotating(45.0, 45.0, 10.0, tf)).empty());
    return e;
  };
  std::vector<Event> e = still_then_move(10.0);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(std::isnan(e.front().survey.md_m));

  d.set_next_depth(1500.0);
  e = still_then_move(100.0);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e.front().survey.md_m, 1500.0);
  e = still_then_move(200.0);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(std::isnan(e.front().survey.md_m));

  // A command without a depth keeps one already set; NaN or infinity clears it.
  d.set_next_depth(1530.0);
  d.request_survey(kNaN);
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 300.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().md_m, 1530.0);
  d.set_next_depth(1560.0);
  d.set_next_depth(std::numeric_limits<double>::infinity());
  d.request_survey();
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 300.0})), StationEvent::command_ready);
  EXPECT_TRUE(std::isnan(d.last().md_m));
  d.set_next_depth(1590.0);
  d.request_survey(1600.0);  // a depth given with the command replaces it
  EXPECT_EQ(feed(d, tool.next({45.0, 45.0, 300.0})), StationEvent::command_ready);
  EXPECT_EQ(d.last().md_m, 1600.0);
}

TEST(StationDetector, NoSurveyYetIsAnEmptyAverage) {
  const StationDetector d(StillConfig{});
  EXPECT_EQ(d.last().frames, 0u);
  EXPECT_TRUE(std::isnan(d.last().md_m));
  EXPECT_FALSE(d.command_pending());
  EXPECT_FALSE(d.surveyed());
  EXPECT_EQ(d.still_seconds(), 0.0);
}

// ---- configuration -----------------------------------------------------------------

TEST(StillConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(StillConfig{}.validate());
  EXPECT_NO_THROW(StationDetector{StillConfig{}});
  EXPECT_EQ(StationDetector{StillConfig{}}.command_capacity(), 2001u);  // 2 s at 1000 Hz, and one
}

TEST(StillConfig, RejectsBadSettingsNamingThem) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    double StillConfig::*field;
    double value;
    const char* name;
  };
  const Bad bad[] = {
      {&StillConfig::still_time_s, 0.0, "still_time_s"},
      {&StillConfig::still_time_s, -1.0, "still_time_s"},
      {&StillConfig::still_time_s, kNaN, "still_time_s"},
      {&StillConfig::still_time_s, 4000.0, "still_time_s"},
      {&StillConfig::max_toolface_change_deg, 0.0, "max_toolface_change_deg"},
      {&StillConfig::max_toolface_change_deg, 180.0, "max_toolface_change_deg"},
      {&StillConfig::max_toolface_change_deg, kNaN, "max_toolface_change_deg"},
      {&StillConfig::gravity_tolerance_g, 0.0, "gravity_tolerance_g"},
      {&StillConfig::gravity_tolerance_g, 3.0, "gravity_tolerance_g"},  // mg typed as g
      {&StillConfig::gravity_tolerance_g, inf, "gravity_tolerance_g"},
      {&StillConfig::max_gravity_axis_change_g, -0.005, "max_gravity_axis_change_g"},
      {&StillConfig::max_gravity_axis_change_g, kNaN, "max_gravity_axis_change_g"},
      {&StillConfig::command_window_s, 0.0, "command_window_s"},
      {&StillConfig::command_window_s, 11.0, "command_window_s"},
      {&StillConfig::command_window_s, inf, "command_window_s"},
  };
  for (const Bad& b : bad) {
    StillConfig c;
    c.*b.field = b.value;
    try {
      c.validate();
      ADD_FAILURE() << b.name << " = " << b.value << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.name), std::string::npos) << e.what();
    }
    EXPECT_THROW(StationDetector{c}, std::invalid_argument) << b.name;
  }
}

TEST(StillConfig, DetectorRejectsABadMaxRate) {
  EXPECT_THROW(StationDetector(StillConfig{}, 0.0), std::invalid_argument);
  EXPECT_THROW(StationDetector(StillConfig{}, -10.0), std::invalid_argument);
  EXPECT_THROW(StationDetector(StillConfig{}, kNaN), std::invalid_argument);
  EXPECT_THROW(StationDetector(StillConfig{}, 20000.0), std::invalid_argument);
  EXPECT_NO_THROW(StationDetector(StillConfig{}, 1.0));
}

TEST(StationEvent, HasNames) {
  EXPECT_STREQ(to_string(StationEvent::none), "none");
  EXPECT_STREQ(to_string(StationEvent::survey_ready), "survey_ready");
  EXPECT_STREQ(to_string(StationEvent::command_ready), "command_ready");
}

}  // namespace
}  // namespace mwd
