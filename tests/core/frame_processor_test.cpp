#include "core/frame_processor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angles.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

using test::SyntheticStation;
using test::SyntheticTool;

SyntheticStation station(double inc, double az, Eigen::Vector3d bias) {
  SyntheticStation s;
  s.inclination_deg = inc;
  s.azimuth_deg = az;
  s.field = {50000.0, 60.0};
  s.interference.bias = bias;
  s.gravity_noise = 0.0005;  // 0.5 mg
  s.field_noise = 20.0;      // nT
  return s;
}

ProcessorConfig config_with_reference(double az) {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::fixed;
  c.reference_azimuth_deg = az;
  c.station.window_frames = 360;
  return c;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// With a small bias the order-3 polynomial describes the error exactly, so
// after the first sweep only noise is left.
TEST(FrameProcessor, FitAtTheStationLeavesNoiseLevelResiduals) {
  const Eigen::Vector3d bias(600.0, -900.0, 400.0);
  SyntheticTool tool(11), quiet(11);
  const SyntheticStation st = station(90.0, 30.0, bias);
  SyntheticStation noise_only = st;
  noise_only.interference.bias.setZero();
  FrameProcessor p(config_with_reference(30.0));

  int installs = 0;
  for (const Frame& f : tool.rotation(st, 360)) installs += p.process(f).fit_event == FitEvent::installed;
  ASSERT_EQ(installs, 1);
  ASSERT_TRUE(p.compensator().has_fit());
  EXPECT_EQ(p.compensator().fit().reference_mode, ReferenceMode::fixed);
  EXPECT_GT(p.compensator().fit().residual_before_max_deg, 1.0);  // there was something to correct

  std::vector<double> raw_err, comp_err, noise_err;
  const auto frames = tool.rotation(st, 360, 0.5);
  const auto clean = quiet.rotation(noise_only, 360, 0.5);  // same seed: same noise
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ProcessedFrame out = p.process(frames[i]);
    raw_err.push_back(angle_diff(out.survey.azimuth_deg, 30.0));
    comp_err.push_back(angle_diff(out.correction.azimuth_deg, 30.0));
    noise_err.push_back(angle_diff(compute_survey(clean[i].g, clean[i].h).azimuth_deg, 30.0));
    EXPECT_FALSE(out.correction.stale);
  }
  EXPECT_GT(rms(raw_err), 0.5);
  EXPECT_LT(rms(comp_err), 1.25 * rms(noise_err) + 0.01) << "noise-only rms " << rms(noise_err);
  EXPECT_LT(p.compensator().fit().residual_after_rms_deg, 0.05);
}

TEST(FrameProcessor, StaysFreshAtTheStationAndGoesStaleAtAnother) {
  const Eigen::Vector3d bias(4000.0, 6200.0, 2000.0);
  SyntheticTool tool(3);
  FrameProcessor p(config_with_reference(30.0));
  const SyntheticStation a = station(90.0, 30.0, bias);
  int installs = 0, stale_frames = 0;
  for (int turn = 0; turn < 5; ++turn)
    for (const Frame& f : tool.rotation(a, 360, turn * 7.0)) {
      const ProcessedFrame out = p.process(f);
      installs += out.fit_event == FitEvent::installed;
      stale_frames += out.correction.stale;
    }
  EXPECT_EQ(installs, 5);  // one refit per full rotation
  EXPECT_EQ(stale_frames, 0);
  EXPECT_TRUE(p.compensator().fit().reference_given);

  // Far away: the fit no longer applies and the given reference lapses.
  const SyntheticStation b = station(60.0, 200.0, bias);
  bool stale = false;
  FitEvent last_fit = FitEvent::none;
  for (int turn = 0; turn < 2; ++turn)
    for (const Frame& f : tool.rotation(b, 360)) {
      const ProcessedFrame out = p.process(f);
      if (!stale && out.correction.stale) {
        EXPECT_FALSE(p.reference().has_given());
      }
      stale = stale || out.correction.stale;
      if (out.fit_event != FitEvent::none) last_fit = out.fit_event;
    }
  EXPECT_TRUE(stale);
  EXPECT_EQ(p.compensator().stale_transitions(), 1u);
  EXPECT_EQ(last_fit, FitEvent::installed);
  // The new station's fit is against its own sweep mean, never the old 30 deg.
  EXPECT_EQ(p.last_sweep_fit().reference.mode, ReferenceMode::sweep_mean);
  EXPECT_GT(std::abs(angle_diff(p.last_sweep_fit().reference.azimuth_deg, 30.0)), 90.0);
  EXPECT_NE(p.last_sweep_fit().reference.fallback_reason, nullptr);
}

TEST(FrameProcessor, CalibrateCommandGivesTheNextSweepItsReference) {
  SyntheticTool tool(5);
  ProcessorConfig cfg;
  cfg.reference_mode = ReferenceMode::sweep_mean;
  FrameProcessor p(cfg);
  const SyntheticStation a = station(90.0, 30.0, {3000.0, -2000.0, 1000.0});
  for (const Frame& f : tool.rotation(a, 360)) p.process(f);
  ASSERT_TRUE(p.compensator().has_fit());
  EXPECT_FALSE(p.compensator().fit().reference_given);
  p.give_reference(30.0);
  for (const Frame& f : tool.rotation(a, 360)) p.process(f);
  EXPECT_TRUE(p.compensator().fit().reference_given);
  EXPECT_DOUBLE_EQ(p.compensator().fit().reference_azimuth_deg, 30.0);
  // A later sweep-mean sweep at the same station cannot push it out.
  double worst = 0.0;
  for (const Frame& f : tool.rotation(a, 360, 3.0)) {
    const ProcessedFrame out = p.process(f);
    worst = std::max(worst, std::abs(angle_diff(out.correction.azimuth_deg, 30.0)));
  }
  EXPECT_TRUE(p.compensator().fit().reference_given);
  EXPECT_LT(worst, 1.0);
}

TEST(FrameProcessor, ReportsTrueAndGridAzimuth) {
  ProcessorConfig cfg;
  cfg.north.declination_deg = 7.5;
  cfg.north.grid_convergence_deg = -1.25;
  FrameProcessor p(cfg);
  SyntheticTool tool(1);
  SyntheticStation st = station(45.0, 355.0, Eigen::Vector3d::Zero());
  st.gravity_noise = st.field_noise = 0.0;
  const ProcessedFrame out = p.process(tool.frame(st, 10.0, 1));
  EXPECT_NEAR(out.azimuth_raw_true_deg, 2.5, 1e-9);
  EXPECT_NEAR(out.azimuth_raw_grid_deg, 3.75, 1e-9);
  EXPECT_NEAR(out.azimuth_true_deg, 2.5, 1e-9);  // no fit yet: compensated = raw
}

TEST(FrameProcessor, BadFramesAreReportedNotFatal) {
  FrameProcessor p(ProcessorConfig{});
  Frame f;
  f.g = {0, 0, 0};
  f.h = {1, 2, 3};
  const ProcessedFrame out = p.process(f);
  EXPECT_EQ(out.survey.status, SurveyStatus::gravity_zero);
  EXPECT_EQ(out.sweep_event, SweepEvent::ignored_bad_survey);
  f.g = {std::nan(""), 0, 1};
  EXPECT_EQ(p.process(f).survey.status, SurveyStatus::gravity_not_finite);
}

TEST(FrameProcessor, InvalidConfigurationIsRefusedAtStart) {
  ProcessorConfig cfg;
  cfg.sweep.sectors = 4;
  EXPECT_THROW(FrameProcessor{cfg}, std::invalid_argument);
  cfg = {};
  cfg.reference_azimuth_deg = std::nan("");
  EXPECT_THROW(FrameProcessor{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace mwd
