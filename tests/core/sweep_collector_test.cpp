#include "core/sweep_collector.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"
#include "core/survey.hpp"

namespace mwd {
namespace {

Survey at(double inc, double az, double tf, double gravity = 1.0) {
  const SensorReadings r = ideal_readings({inc, az, tf}, {50000.0, 60.0}, {}, gravity);
  return compute_survey(r.g, r.h);
}

constexpr std::int64_t kMs = 1'000'000;

TEST(SweepCollector, SectorsAreCentredOnMultiplesOfTheWidth) {
  const SweepCollector c(SweepConfig{});
  EXPECT_EQ(c.sector_of(0.0), 0);
  EXPECT_EQ(c.sector_of(14.99), 0);
  EXPECT_EQ(c.sector_of(-14.99), 0);
  EXPECT_EQ(c.sector_of(345.01), 0);
  EXPECT_EQ(c.sector_of(15.0), 1);
  EXPECT_EQ(c.sector_of(30.0), 1);
  EXPECT_EQ(c.sector_of(330.0), 11);
  EXPECT_EQ(c.sector_of(360.0), 0);
}

TEST(SweepCollector, ValidatesItsConfiguration) {
  SweepConfig bad;
  bad.sectors = 6;  // order 3 needs 7
  EXPECT_THROW(SweepCollector{bad}, std::invalid_argument);
  bad.order = 2;
  EXPECT_NO_THROW(SweepCollector{bad});
  bad.sectors = 100;
  EXPECT_THROW(SweepCollector{bad}, std::invalid_argument);
  SweepConfig zero;
  zero.min_samples_per_sector = 0;
  EXPECT_THROW(SweepCollector{zero}, std::invalid_argument);
}

TEST(SweepCollector, CompletesAfterEverySectorHasEnoughSamples) {
  SweepConfig cfg;
  cfg.min_samples_per_sector = 2;
  SweepCollector c(cfg);
  std::int64_t t = 0;
  std::vector<int> completed_at;
  // 10 deg steps: each 30-deg sector gets 3 samples per rotation. The first
  // sweep completes when sector 11 (315..345) gets its second, at 330 deg;
  // the next starts from the following sample.
  for (int i = 0; i < 72; ++i)
    if (c.add(at(90.0, 30.0, 10.0 * i), t += 10 * kMs) == SweepEvent::complete) completed_at.push_back(i);
  EXPECT_EQ(completed_at, (std::vector<int>{33, 68}));
  const Sweep& w = c.sweep();
  EXPECT_EQ(w.sectors, 12);
  for (int k = 0; k < 12; ++k) {
    EXPECT_NEAR(angle_diff(w.sector[k].toolface_deg, 30.0 * k), 0.0, 1e-9) << k;  // circular, incl. sector 0
    EXPECT_NEAR(w.sector[k].azimuth_raw_deg, 30.0, 1e-9);
    EXPECT_NEAR(w.sector[k].inclination_deg, 90.0, 1e-9);
    EXPECT_GE(w.sector[k].count, 2u);
  }
  EXPECT_NEAR(w.azimuth_raw_mean_deg, 30.0, 1e-9);
}

TEST(SweepCollector, StepwiseAndReverseRotationBothCount) {
  for (int dir : {+1, -1}) {
    SweepCollector c(SweepConfig{});
    std::int64_t t = 0;
    SweepEvent last = SweepEvent::added;
    for (int step = 0; step < 12 && last != SweepEvent::complete; ++step)
      for (int k = 0; k < 3; ++k) last = c.add(at(45.0, 200.0, dir * 30.0 * step), t += 100 * kMs);
    EXPECT_EQ(last, SweepEvent::complete) << dir;
    EXPECT_EQ(c.sweep().samples, 36u);
  }
}

TEST(SweepCollector, ProgressIsReportedAndResetAfterCompletion) {
  SweepCollector c(SweepConfig{});
  std::int64_t t = 0;
  for (int k = 0; k < 3; ++k) c.add(at(45.0, 10.0, 0.0), t += kMs);
  EXPECT_EQ(c.sectors_filled(), 1);
  EXPECT_EQ(c.filled_mask(), 1u);
  for (int s = 1; s < 12; ++s)
    for (int k = 0; k < 3; ++k) c.add(at(45.0, 10.0, 30.0 * s), t += kMs);
  EXPECT_EQ(c.sweeps_completed(), 1u);
  EXPECT_EQ(c.sectors_filled(), 0);
  EXPECT_EQ(c.samples(), 0u);
}

TEST(SweepCollector, LeavingTheStationStartsAgain) {
  SweepCollector c(SweepConfig{});
  std::int64_t t = 0;
  for (int s = 0; s < 11; ++s)
    for (int k = 0; k < 3; ++k) c.add(at(45.0, 10.0, 30.0 * s), t += kMs);
  EXPECT_EQ(c.sectors_filled(), 11);
  EXPECT_EQ(c.add(at(46.5, 10.0, 330.0), t += kMs), SweepEvent::restarted_inclination);
  EXPECT_EQ(c.sectors_filled(), 0);
  EXPECT_EQ(c.samples(), 1u);  // the new sweep starts with that sample
  EXPECT_EQ(c.restarts(), 1u);
  // Within tolerance (1 deg) is the same station.
  EXPECT_EQ(c.add(at(47.3, 10.0, 0.0), t += kMs), SweepEvent::added);
}

TEST(SweepCollector, UnstableGravityAndTimeoutRestart) {
  SweepCollector c(SweepConfig{});
  std::int64_t t = 0;
  c.add(at(45.0, 10.0, 0.0), t += kMs);
  EXPECT_EQ(c.add(at(45.0, 10.0, 30.0, 1.05), t += kMs), SweepEvent::restarted_gravity);
  EXPECT_EQ(c.add(at(45.0, 10.0, 60.0, 1.05), t += 301'000 * kMs), SweepEvent::restarted_timeout);
}

TEST(SweepCollector, IgnoresBadAndVerticalSurveys) {
  SweepCollector c(SweepConfig{});
  EXPECT_EQ(c.add(compute_survey({0, 0, 0}, {1, 0, 0}), 0), SweepEvent::ignored_bad_survey);
  EXPECT_EQ(c.add(at(0.1, 10.0, 0.0), 0), SweepEvent::ignored_azimuth_undefined);
  EXPECT_EQ(c.samples(), 0u);
}

TEST(SweepCollector, ToolfaceKindChangeRestarts) {
  SweepConfig cfg;
  cfg.inclination_tolerance_deg = 5.0;
  SweepCollector c(cfg);
  c.add(at(6.0, 10.0, 0.0), 1);                                                   // gravity toolface
  EXPECT_EQ(c.add(at(4.0, 10.0, 30.0), 2), SweepEvent::restarted_toolface_kind);  // magnetic
}

}  // namespace
}  // namespace mwd
