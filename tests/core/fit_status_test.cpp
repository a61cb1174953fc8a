// The fit's lifecycle: the transition table of FitLifecycle::set_status(),
// then every transition as the compensator and the frame processor make it,
// on frames of known truth.
#include "core/fit_status.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "core/compensator.hpp"
#include "core/frame_processor.hpp"
#include "core/sensor_model.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

constexpr std::array<FitStatus, 5> kAll{FitStatus::no_fit, FitStatus::fitting, FitStatus::active, FitStatus::stale,
                                        FitStatus::refused};

// A lifecycle brought to s along allowed transitions.
FitLifecycle at(FitStatus s) {
  FitLifecycle l;
  if (s == FitStatus::stale) {
    EXPECT_TRUE(l.set_status(FitStatus::active));
  }
  EXPECT_TRUE(l.set_status(s));
  EXPECT_EQ(l.status(), s);
  return l;
}

TEST(FitLifecycle, StartsWithNoFit) {
  const FitLifecycle l;
  EXPECT_EQ(l.status(), FitStatus::no_fit);
  EXPECT_EQ(l.stale_transitions(), 0u);
  EXPECT_FALSE(has_fit(l.status()));
}

TEST(FitLifecycle, HasFitOnlyWhenActiveOrStale) {
  EXPECT_FALSE(has_fit(FitStatus::no_fit));
  EXPECT_FALSE(has_fit(FitStatus::fitting));
  EXPECT_TRUE(has_fit(FitStatus::active));
  EXPECT_TRUE(has_fit(FitStatus::stale));
  EXPECT_FALSE(has_fit(FitStatus::refused));
}

TEST(FitLifecycle, NamesEveryStatus) {
  EXPECT_STREQ(to_string(FitStatus::no_fit), "no fit");
  EXPECT_STREQ(to_string(FitStatus::fitting), "fitting");
  EXPECT_STREQ(to_string(FitStatus::active), "active");
  EXPECT_STREQ(to_string(FitStatus::stale), "stale");
  EXPECT_STREQ(to_string(FitStatus::refused), "refused");
}

// Every (from, to) pair: the allowed ones move the status, the others change nothing.
TEST(FitLifecycle, TransitionTable) {
  // rows: from; columns: to, in kAll's order (no_fit, fitting, active, stale, refused)
  constexpr bool kAllowed[5][5] = {
      /* no_fit  */ {true, true, true, false, true},
      /* fitting */ {true, true, true, false, true},
      /* active  */ {true, false, true, true, true},
      /* stale   */ {true, false, true, true, true},
      /* refused */ {true, false, true, false, true},
  };
  for (std::size_t f = 0; f < kAll.size(); ++f) {
    for (std::size_t t = 0; t < kAll.size(); ++t) {
      const std::string pair = std::string(to_string(kAll[f])) + " -> " + to_string(kAll[t]);
      EXPECT_EQ(fit_transition_allowed(kAll[f], kAll[t]), kAllowed[f][t]) << pair;
      FitLifecycle l = at(kAll[f]);
      EXPECT_EQ(l.set_status(kAll[t]), kAllowed[f][t]) << pair;
      EXPECT_EQ(l.status(), kAllowed[f][t] ? kAll[t] : kAll[f]) << pair;
    }
  }
}

TEST(FitLifecycle, CountsOnlyActiveToStale) {
  FitLifecycle l;
  EXPECT_FALSE(l.set_status(FitStatus::stale));  // no fit: nothing to go stale
  EXPECT_EQ(l.stale_transitions(), 0u);
  l.set_status(FitStatus::active);
  l.set_status(FitStatus::stale);
  l.set_status(FitStatus::stale);  // staying is no transition
  EXPECT_EQ(l.stale_transitions(), 1u);
  l.set_status(FitStatus::active);
  l.set_status(FitStatus::stale);
  EXPECT_EQ(l.stale_transitions(), 2u);
  l.set_status(FitStatus::refused);
  l.set_status(FitStatus::no_fit);
  EXPECT_EQ(l.stale_transitions(), 2u) << "the count survives the fit";
}

// ---- the compensator: the fit and its status together ------------------------

Survey survey_at(double inc, double az, double tf) {
  const SensorReadings r = ideal_readings({inc, az, tf}, {50000.0, 60.0});
  return compute_survey(r.g, r.h);
}

ActiveFit fit_at(double inc, double az, bool given = false) {
  ActiveFit f;
  f.polynomial.order = 1;
  f.station_inclination_deg = inc;
  f.station_azimuth_deg = az;
  f.reference_given = given;
  f.id = 7;
  return f;
}

StationTolerance small_window() {
  StationTolerance t;
  t.window_frames = 5;
  return t;
}

TEST(CompensatorStatus, SweepProgressMovesOnlyAStatusWithoutAFit) {
  Compensator c(small_window());
  c.sweep_progress(0);
  EXPECT_EQ(c.status(), FitStatus::no_fit);
  c.sweep_progress(2);
  EXPECT_EQ(c.status(), FitStatus::fitting);
  c.sweep_progress(0);  // the sweep restarted
  EXPECT_EQ(c.status(), FitStatus::no_fit);
  c.sweep_progress(1);
  ASSERT_EQ(c.install(fit_at(45.0, 100.0)), InstallResult::installed);
  EXPECT_EQ(c.status(), FitStatus::active);
  c.sweep_progress(5);  // the next sweep does not hide the fit in force
  EXPECT_EQ(c.status(), FitStatus::active);
  c.refuse(true);
  ASSERT_EQ(c.status(), FitStatus::refused);
  c.sweep_progress(3);  // nor the refusal
  EXPECT_EQ(c.status(), FitStatus::refused);
  c.sweep_progress(0);
  EXPECT_EQ(c.status(), FitStatus::refused);
}

TEST(CompensatorStatus, RefusedWithoutAFitOrWhenTheFitIsDropped) {
  Compensator c(small_window());
  c.sweep_progress(4);
  c.refuse(false);
  EXPECT_EQ(c.status(), FitStatus::refused);
  EXPECT_FALSE(c.has_fit());

  ASSERT_EQ(c.install(fit_at(45.0, 100.0)), InstallResult::installed);
  c.refuse(false);  // the fit in force stays
  EXPECT_EQ(c.status(), FitStatus::active);
  EXPECT_EQ(c.fit().id, 7u);

  c.refuse(true);  // dropped with the refusal
  EXPECT_EQ(c.status(), FitStatus::refused);
  EXPECT_FALSE(c.has_fit());
  EXPECT_EQ(c.fit().id, 0u);
  const Correction k = c.correct(survey_at(45.0, 100.0, 0.0));
  EXPECT_FALSE(k.has_fit);
  EXPECT_FALSE(k.stale);
}

TEST(CompensatorStatus, StaleAndBackThroughTheStationCheck) {
  Compensator c(small_window());
  ASSERT_EQ(c.install(fit_at(45.0, 100.0)), InstallResult::installed);
  for (int i = 0; i < 10; ++i) c.correct(survey_at(45.0, 100.0, i * 72.0));
  EXPECT_EQ(c.status(), FitStatus::active);
  for (int i = 0; i < 10; ++i) c.correct(survey_at(45.0, 120.0, i * 72.0));
  EXPECT_EQ(c.status(), FitStatus::stale);
  EXPECT_TRUE(c.has_fit());
  EXPECT_TRUE(c.stale());
  for (int i = 0; i < 10; ++i) c.correct(survey_at(45.0, 100.0, i * 72.0));
  EXPECT_EQ(c.status(), FitStatus::active);
  EXPECT_EQ(c.stale_transitions(), 1u);
  // A stale fit is replaced by any new one, and the new one is active.
  for (int i = 0; i < 10; ++i) c.correct(survey_at(60.0, 100.0, i * 72.0));
  ASSERT_EQ(c.status(), FitStatus::stale);
  c.refuse(true);
  ASSERT_EQ(c.install(fit_at(60.0, 100.0)), InstallResult::installed);
  EXPECT_EQ(c.status(), FitStatus::active);
}

TEST(CompensatorStatus, AGivenReferenceRefusalLeavesTheStatus) {
  Compensator c(small_window());
  ASSERT_EQ(c.install(fit_at(45.0, 100.0, true)), InstallResult::installed);
  EXPECT_EQ(c.install(fit_at(45.0, 100.0, false)), InstallResult::refused_would_replace_given_reference);
  EXPECT_EQ(c.status(), FitStatus::active);
  EXPECT_TRUE(c.fit().reference_given);
}

TEST(CompensatorStatus, ClearGoesBackToNoFit) {
  Compensator c(small_window());
  ASSERT_EQ(c.install(fit_at(45.0, 100.0)), InstallResult::installed);
  c.clear();
  EXPECT_EQ(c.status(), FitStatus::no_fit);
  EXPECT_FALSE(c.has_fit());
  EXPECT_FALSE(c.stale());
}

// ---- the frame processor: the statuses a run goes through --------------------

using test::SyntheticStation;
using test::SyntheticTool;

SyntheticStation station(double inc, double az) {
  SyntheticStation s;
  s.inclination_deg = inc;
  s.azimuth_deg = az;
  s.field = {50000.0, 60.0};
  s.interference.bias = Eigen::Vector3d(600.0, -900.0, 400.0);
  s.gravity_noise = 0.0005;
  s.field_noise = 20.0;
  return s;
}

ProcessorConfig fixed_reference(double az) {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::fixed;
  c.reference_azimuth_deg = az;
  c.station.window_frames = 36;
  c.station_surveys = false;
  return c;
}

TEST(FrameProcessorStatus, NoFitFittingActiveStaleActive) {
  SyntheticTool tool(3);
  FrameProcessor p(fixed_reference(30.0));
  EXPECT_EQ(p.fit_status(), FitStatus::no_fit);
  const auto sweep = tool.rotation(station(90.0, 30.0), 360);
  bool saw_fitting = false;
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const ProcessedFrame out = p.process(sweep[i]);
    EXPECT_EQ(out.fit_status, p.fit_status());
    if (out.fit_event == FitEvent::installed) {
      EXPECT_EQ(out.fit_status, FitStatus::active);
      break;
    }
    // no fit until the first sector holds its samples, fitting from then on
    EXPECT_EQ(out.fit_status, out.sectors_filled > 0 ? FitStatus::fitting : FitStatus::no_fit) << i;
    saw_fitting = saw_fitting || out.fit_status == FitStatus::fitting;
  }
  EXPECT_TRUE(saw_fitting);
  ASSERT_EQ(p.fit_status(), FitStatus::active);
  // Sliding (toolface still, so no sweep completes) at another station:
  // stale. Then back: active again.
  const auto slide = [&](double az) {
    for (int i = 0; i < 72; ++i) p.process(tool.frame(station(90.0, az), 45.0, tool.now_ns() + 10'000'000));
  };
  slide(60.0);
  EXPECT_EQ(p.fit_status(), FitStatus::stale);
  EXPECT_EQ(p.compensator().stale_transitions(), 1u);
  slide(30.0);
  EXPECT_EQ(p.fit_status(), FitStatus::active);
}

TEST(FrameProcessorStatus, RefusedWithoutAFitThenActiveOnceAFitIsMade) {
  ProcessorConfig c = fixed_reference(30.0);
  c.max_fit_residual_rms_deg = 1e-9;  // no fit can meet it
  SyntheticTool tool(4);
  FrameProcessor p(c);
  FitEvent last = FitEvent::none;
  for (const Frame& f : tool.rotation(station(90.0, 30.0), 360)) {
    const ProcessedFrame out = p.process(f);
    if (out.fit_event != FitEvent::none) last = out.fit_event;
  }
  EXPECT_EQ(last, FitEvent::refused_residual);
  EXPECT_EQ(p.fit_status(), FitStatus::refused);
  EXPECT_EQ(p.fits_refused(), 1u);
  // The next sweep is being collected: still refused, not fitting.
  for (const Frame& f : tool.rotation(station(90.0, 30.0), 100)) p.process(f);
  EXPECT_GT(p.collector().sectors_filled(), 0);
  EXPECT_EQ(p.fit_status(), FitStatus::refused);

  // A restored fit makes it active.
  FrameProcessor q(c);
  ActiveFit saved;
  saved.polynomial.order = 1;
  saved.station_inclination_deg = 90.0;
  saved.station_azimuth_deg = 30.0;
  saved.id = 3;
  ASSERT_EQ(q.restore(saved), InstallResult::installed);
  EXPECT_EQ(q.fit_status(), FitStatus::active);
}

TEST(FrameProcessorStatus, ARefusedSweepKeepsTheFitInForce) {
  ProcessorConfig c = fixed_reference(30.0);
  SyntheticTool tool(5);
  FrameProcessor p(c);
  for (const Frame& f : tool.rotation(station(90.0, 30.0), 360)) p.process(f);
  ASSERT_EQ(p.fit_status(), FitStatus::active);
  const std::uint64_t id = p.compensator().fit().id;
  // A sweep-mean fit may not replace a fit made with a given reference at
  // its station: the sweep is refused and that fit stays active.
  c.reference_azimuth_deg.reset();
  c.reference_mode = ReferenceMode::sweep_mean;
  FrameProcessor q(c);
  ActiveFit given = p.compensator().fit();
  given.reference_given = true;
  ASSERT_EQ(q.restore(given), InstallResult::installed);
  FitEvent last = FitEvent::none;
  for (const Frame& f : tool.rotation(station(90.0, 30.0), 360)) {
    const ProcessedFrame out = q.process(f);
    if (out.fit_event != FitEvent::none) last = out.fit_event;
  }
  EXPECT_EQ(last, FitEvent::refused_given_reference);
  EXPECT_EQ(q.fit_status(), FitStatus::active);
  EXPECT_EQ(q.compensator().fit().id, id);
  EXPECT_EQ(q.fits_refused(), 1u);
}

// In vector mode a refused sweep drops a fit made on an older vector
// solution with it: active -> refused.
TEST(FrameProcessorStatus, ARefusedSweepDropsAFitOnAnOutdatedVectorBasis) {
  const EarthField field{50000.0, 60.0};
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::vector;
  c.reference_field = field;
  c.station.window_frames = 36;
  c.station_surveys = false;
  c.max_fit_residual_rms_deg = 1e-9;  // every sweep's fit is refused
  FrameProcessor p(c);
  VectorSolution solution;
  solution.valid = true;
  solution.id = 1;
  solution.bias = Eigen::Vector3d(600.0, -900.0, 400.0);
  p.restore_vector(solution);
  ActiveFit saved;
  saved.polynomial.order = 1;
  saved.station_inclination_deg = 90.0;
  saved.station_azimuth_deg = 30.0;
  saved.reference_mode = ReferenceMode::vector;
  saved.vector_id = 1;
  ASSERT_EQ(p.restore(saved), InstallResult::installed);
  ASSERT_EQ(p.fit_status(), FitStatus::active);

  SyntheticTool tool(6);
  VectorEvent vector_event = VectorEvent::none;
  FitEvent fit_event = FitEvent::none;
  for (const Frame& f : tool.rotation(station(90.0, 30.0), 360)) {
    const ProcessedFrame out = p.process(f);
    if (out.fit_event != FitEvent::none) {
      vector_event = out.vector_event;
      fit_event = out.fit_event;
    }
  }
  ASSERT_EQ(vector_event, VectorEvent::installed);  // a new solution: the saved fit's basis is outdated
  EXPECT_EQ(fit_event, FitEvent::refused_residual);
  EXPECT_EQ(p.fit_status(), FitStatus::refused);
  EXPECT_FALSE(p.compensator().has_fit());
}

}  // namespace
}  // namespace mwd
