// The vector model inside the per-frame processor: the vector reference mode,
// the multi-station joint solve, vector-corrected azimuths at every station,
// the survey QC, and what survives a restart. Known truth from the sensor model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/angles.hpp"
#include "core/frame_processor.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

using test::SyntheticStation;
using test::SyntheticTool;

const EarthField kField{50000.0, 60.0};
const Eigen::Vector3d kBias(4000.0, 6200.0, 2000.0);

SyntheticStation station(double inc, double az, const Eigen::Vector3d& bias = kBias) {
  SyntheticStation s;
  s.inclination_deg = inc;
  s.azimuth_deg = az;
  s.field = kField;
  s.interference.bias = bias;
  s.gravity_noise = 0.0005;
  s.field_noise = 20.0;
  return s;
}

ProcessorConfig vector_config() {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::vector;
  c.reference_field = kField;
  c.station.window_frames = 360;
  return c;
}

struct Feed {
  int fits = 0;
  int vector_installs = 0;
  int vector_weak = 0;
  double worst_error_deg = 0.0;  // compensated against the truth
  CircularMean compensated;
  double worst_vector_error_deg = 0.0;  // vector-corrected against the truth
  CircularMean vector;
  CorrectionModel last_model = CorrectionModel::none;
  bool any_qc_failure = false;
  bool last_stale = false;
};

Feed feed(FrameProcessor& p, SyntheticTool& tool, const SyntheticStation& st, int frames, bool measure = true) {
  Feed f;
  for (const Frame& fr : tool.rotation(st, frames, 0.37)) {
    const ProcessedFrame out = p.process(fr);
    f.fits += out.fit_event == FitEvent::installed;
    f.vector_installs += out.vector_event == VectorEvent::installed;
    f.vector_weak += out.vector_event == VectorEvent::weak;
    if (measure) {
      f.worst_error_deg = std::max(f.worst_error_deg, std::abs(angle_diff(out.correction.azimuth_deg, st.azimuth_deg)));
      f.compensated.add(out.correction.azimuth_deg);
      if (out.has_vector) {
        f.worst_vector_error_deg =
            std::max(f.worst_vector_error_deg, std::abs(angle_diff(out.vector_survey.azimuth_deg, st.azimuth_deg)));
        f.vector.add(out.vector_survey.azimuth_deg);
      }
    }
    f.last_model = out.model;
    f.any_qc_failure = f.any_qc_failure || !out.qc.pass();
    f.last_stale = out.correction.stale;
  }
  return f;
}

TEST(VectorMode, ConfigurationNeedsAReferenceField) {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::vector;
  EXPECT_THROW(FrameProcessor{c}, std::invalid_argument);
  c.reference_field = kField;
  c.vector_enabled = false;
  EXPECT_THROW(FrameProcessor{c}, std::invalid_argument);
  c.vector_enabled = true;
  EXPECT_NO_THROW(FrameProcessor{c});
  c.reference_field = EarthField{50000.0, 95.0};
  EXPECT_THROW(FrameProcessor{c}, std::invalid_argument);
}

// One sweep at I 90, A 30 gives the bias; the polynomial is then fitted on
// top of it against the vector model's station azimuth; carried to another
// station the vector model alone keeps the azimuth right.
TEST(VectorMode, OneSweepGivesTheBiasAndCarriesItToOtherStations) {
  SyntheticTool tool(21);
  FrameProcessor p(vector_config());
  const Feed first = feed(p, tool, station(90.0, 30.0), 360, false);
  ASSERT_EQ(first.vector_installs, 1);
  ASSERT_EQ(first.fits, 1);
  const VectorTracker* v = p.vector();
  ASSERT_NE(v, nullptr);
  ASSERT_TRUE(v->solution().valid);
  const double bias_error = (v->solution().bias - kBias).cwiseAbs().maxCoeff();
  std::printf("bias (%.1f, %.1f, %.1f), error %.2f nT\n", v->solution().bias.x(), v->solution().bias.y(),
              v->solution().bias.z(), bias_error);
  EXPECT_LT(bias_error, 50.0);
  EXPECT_EQ(p.compensator().fit().reference_mode, ReferenceMode::vector);
  EXPECT_EQ(p.compensator().fit().vector_id, v->solution().id);
  EXPECT_NEAR(angle_diff(p.compensator().fit().reference_azimuth_deg, 30.0), 0.0, 0.1);

  // At the fit's station: vector plus polynomial.
  const Feed at_station = feed(p, tool, station(90.0, 30.0), 360);
  EXPECT_EQ(at_station.last_model, CorrectionModel::vector_polynomial);
  EXPECT_LT(at_station.worst_error_deg, 0.3);
  EXPECT_NEAR(angle_diff(at_station.compensated.mean_deg(), 30.0), 0.0, 0.1);

  // Elsewhere: the bias of that one sweep corrects every frame (the new
  // station's own sweep completes only on the last frame); then the processor
  // refits there and the compensated azimuth is vector plus the new polynomial.
  for (const auto& [inc, az] : std::vector<std::pair<double, double>>{{60.0, 75.0}, {30.0, 200.0}, {120.0, 150.0}}) {
    FrameProcessor q(vector_config());
    feed(q, tool, station(90.0, 30.0), 360, false);
    const Feed carried = feed(q, tool, station(inc, az), 360);
    std::printf("I %.0f A %.0f carried: worst %.3f deg, mean error %.4f deg\n", inc, az, carried.worst_vector_error_deg,
                angle_diff(carried.vector.mean_deg(), az));
    EXPECT_LT(carried.worst_vector_error_deg, 0.5) << inc << " " << az;
    EXPECT_LT(std::abs(angle_diff(carried.vector.mean_deg(), az)), 0.15);
    const Feed refitted = feed(q, tool, station(inc, az), 360);
    EXPECT_EQ(refitted.last_model, CorrectionModel::vector_polynomial);
    EXPECT_LT(refitted.worst_error_deg, 0.5) << inc << " " << az;
    EXPECT_EQ(q.vector()->solution().stations, 2);
  }
}

TEST(VectorMode, StaleFitLeavesTheVectorModelAlone) {
  SyntheticTool tool(22);
  ProcessorConfig c = vector_config();
  c.vector.max_stations = 1;
  FrameProcessor p(c);
  feed(p, tool, station(90.0, 30.0), 360, false);
  ASSERT_TRUE(p.vector()->solution().valid);
  // Move without completing a sweep: a quarter rotation at a time is not a sweep.
  const SyntheticStation there = station(45.0, 10.0);
  ProcessedFrame out;
  for (int i = 0; i < 400; ++i) out = p.process(tool.frame(there, 5.0, tool.now_ns() + 10'000'000));
  EXPECT_TRUE(out.correction.stale);
  EXPECT_EQ(out.model, CorrectionModel::vector);
  EXPECT_DOUBLE_EQ(out.correction.azimuth_deg, out.vector_survey.azimuth_deg);
  EXPECT_LT(std::abs(angle_diff(out.correction.azimuth_deg, 10.0)), 0.5);
  EXPECT_GT(std::abs(angle_diff(out.survey.azimuth_deg, 10.0)), 2.0);  // the raw azimuth is off
}

TEST(VectorMode, NoGoZoneIsRefusedAndASecondStationLiftsIt) {
  SyntheticTool tool(23);
  FrameProcessor p(vector_config());
  const Feed east = feed(p, tool, station(90.0, 90.0), 360, false);
  EXPECT_EQ(east.vector_weak, 1);
  EXPECT_EQ(east.vector_installs, 0);
  EXPECT_FALSE(p.vector()->solution().valid);
  EXPECT_NE(p.vector()->last_reason().find("weak"), std::string::npos) << p.vector()->last_reason();
  // The polynomial fell back to the sweep mean and said why.
  EXPECT_EQ(p.last_sweep_fit().reference.mode, ReferenceMode::sweep_mean);
  ASSERT_NE(p.last_sweep_fit().reference.fallback_reason, nullptr);
  EXPECT_NE(std::string(p.last_sweep_fit().reference.fallback_reason).find("weak"), std::string::npos);

  const Feed second = feed(p, tool, station(60.0, 30.0), 360, false);
  EXPECT_EQ(second.vector_installs, 1);
  ASSERT_TRUE(p.vector()->solution().valid);
  EXPECT_EQ(p.vector()->solution().stations, 2);
  EXPECT_LT((p.vector()->solution().bias - kBias).cwiseAbs().maxCoeff(), 50.0);
  // Back at the east-west station the carried bias holds within the 0.5 deg bound.
  FrameProcessor q(vector_config());
  feed(q, tool, station(90.0, 90.0), 360, false);
  feed(q, tool, station(60.0, 30.0), 360, false);
  const Feed back = feed(q, tool, station(90.0, 90.0), 720);
  EXPECT_LT(back.worst_error_deg, 0.5);
}

TEST(VectorMode, OtherModesShowTheVectorAzimuthBesideTheSeedCorrection) {
  SyntheticTool tool(24);
  ProcessorConfig c = vector_config();
  c.reference_mode = ReferenceMode::sweep_mean;
  FrameProcessor p(c);
  feed(p, tool, station(90.0, 30.0), 360, false);
  ASSERT_TRUE(p.vector()->solution().valid);
  EXPECT_EQ(p.compensator().fit().vector_id, 0u);
  const ProcessedFrame out = p.process(tool.frame(station(90.0, 30.0), 90.0, tool.now_ns() + 10'000'000));
  EXPECT_TRUE(out.has_vector);
  EXPECT_EQ(out.model, CorrectionModel::polynomial);
  EXPECT_LT(std::abs(angle_diff(out.vector_survey.azimuth_deg, 30.0)), 0.5);
}

TEST(VectorMode, QcFlagsTripOnAWrongReferenceABadScaleAndANewMagnet) {
  // Wrong reference field: 1000 nT too strong.
  {
    SyntheticTool tool(25);
    ProcessorConfig c = vector_config();
    c.reference_mode = ReferenceMode::sweep_mean;
    c.vector_enabled = false;
    c.reference_field = EarthField{51000.0, 60.0};
    FrameProcessor p(c);
    const ProcessedFrame out = p.process(tool.frame(station(90.0, 30.0, Eigen::Vector3d::Zero()), 0.0, 1));
    ASSERT_TRUE(out.qc.field.checked);
    EXPECT_FALSE(out.qc.field.pass);
    EXPECT_NEAR(out.qc.field.error(), -1000.0, 100.0);
    EXPECT_TRUE(out.qc.gravity.pass);
    EXPECT_TRUE(out.qc.dip.pass);
  }
  // A bad accelerometer scale: 1 % too large reads 1.01 g.
  {
    SyntheticTool tool(26);
    ProcessorConfig c = vector_config();
    FrameProcessor p(c);
    Frame f = tool.frame(station(90.0, 30.0, Eigen::Vector3d::Zero()), 0.0, 1);
    f.g *= 1.01;
    const ProcessedFrame out = p.process(f);
    EXPECT_FALSE(out.qc.gravity.pass);
    EXPECT_NEAR(out.qc.gravity.error(), 0.01, 0.002);
    EXPECT_FALSE(out.qc.pass());
  }
  // A magnet added mid-run: the bias in force no longer matches the tool.
  {
    SyntheticTool tool(27);
    FrameProcessor p(vector_config());
    const Feed before = feed(p, tool, station(90.0, 30.0), 360, false);
    ASSERT_TRUE(p.vector()->solution().valid);
    const Feed clean = feed(p, tool, station(90.0, 30.0), 100, false);
    EXPECT_FALSE(clean.any_qc_failure);
    const Feed magnet = feed(p, tool, station(90.0, 30.0, kBias + Eigen::Vector3d(1500.0, 0.0, 1500.0)), 20, false);
    EXPECT_TRUE(magnet.any_qc_failure);
    (void)before;
  }
  // Without a reference field only gravity is checked.
  {
    SyntheticTool tool(28);
    ProcessorConfig c;
    FrameProcessor p(c);
    const ProcessedFrame out = p.process(tool.frame(station(90.0, 30.0, Eigen::Vector3d::Zero()), 0.0, 1));
    EXPECT_TRUE(out.qc.gravity.checked);
    EXPECT_FALSE(out.qc.field.checked);
    EXPECT_FALSE(out.qc.dip.checked);
    EXPECT_FALSE(out.has_vector);
  }
}

TEST(VectorMode, RestoreNeedsTheVectorSolutionTheFitWasMadeOn) {
  SyntheticTool tool(29);
  FrameProcessor p(vector_config());
  feed(p, tool, station(90.0, 30.0), 360, false);
  ASSERT_TRUE(p.vector()->solution().valid);
  const ActiveFit fit = p.compensator().fit();
  const VectorSolution sol = p.vector()->solution();

  FrameProcessor without(vector_config());
  EXPECT_EQ(without.restore(fit), InstallResult::refused_vector_basis);
  EXPECT_FALSE(without.compensator().has_fit());

  FrameProcessor with(vector_config());
  with.restore_vector(sol);
  EXPECT_EQ(with.restore(fit), InstallResult::installed);
  const ProcessedFrame out = with.process(tool.frame(station(90.0, 30.0), 120.0, tool.now_ns() + 10'000'000));
  EXPECT_EQ(out.model, CorrectionModel::vector_polynomial);
  EXPECT_LT(std::abs(angle_diff(out.correction.azimuth_deg, 30.0)), 0.5);
}

// A still tool gives one station survey with every azimuth, its QC and the
// model used; a survey command gives one at once, with its depth.
TEST(StationSurveys, StillToolAndCommandGiveSurveysWithTheCorrectionInForce) {
  SyntheticTool tool(31);
  FrameProcessor p(vector_config());
  const SyntheticStation st = station(90.0, 30.0);
  feed(p, tool, st, 360, false);
  ASSERT_TRUE(p.vector()->solution().valid);
  int surveys = 0;
  StationSurvey got;
  for (int i = 0; i < 1500; ++i) {  // 15 s still at 100 Hz
    const ProcessedFrame out = p.process(tool.frame(st, 123.0, tool.now_ns() + 10'000'000));
    if (out.station_survey) {
      ++surveys;
      got = p.last_station_survey();
      EXPECT_NEAR(i, 1000, 2);  // after the default 10 s still time
    }
  }
  ASSERT_EQ(surveys, 1);
  EXPECT_EQ(got.trigger, SurveyTrigger::still);
  EXPECT_TRUE(std::isnan(got.md_m));
  EXPECT_GE(got.frames, 990u);
  EXPECT_NEAR(got.inclination_deg, 90.0, 0.02);
  EXPECT_EQ(got.model, CorrectionModel::vector_polynomial);
  EXPECT_LT(std::abs(angle_diff(got.azimuth_compensated_deg, 30.0)), 0.1);
  EXPECT_LT(std::abs(angle_diff(got.azimuth_vector_deg, 30.0)), 0.1);
  EXPECT_GT(std::abs(angle_diff(got.azimuth_raw_deg, 30.0)), 1.0);
  EXPECT_TRUE(got.qc.pass());
  EXPECT_TRUE(got.qc.field.checked);
  EXPECT_NEAR(got.total_field, 50000.0, 30.0);
  EXPECT_NEAR(got.dip_deg, 60.0, 0.05);
  EXPECT_EQ(got.fit_id, p.compensator().fit().id);

  p.request_survey(1234.5);
  const ProcessedFrame out = p.process(tool.frame(st, 200.0, tool.now_ns() + 10'000'000));
  ASSERT_TRUE(out.station_survey);
  EXPECT_EQ(p.last_station_survey().trigger, SurveyTrigger::command);
  EXPECT_DOUBLE_EQ(p.last_station_survey().md_m, 1234.5);
  EXPECT_EQ(p.station_surveys(), 2u);
}

TEST(StationSurveys, QcOfASurveyFailsOnAWrongReference) {
  SyntheticTool tool(32);
  ProcessorConfig c = vector_config();
  c.reference_mode = ReferenceMode::sweep_mean;
  c.vector_enabled = false;
  c.reference_field = EarthField{50000.0, 60.5};  // dip 0.5 deg off
  FrameProcessor p(c);
  const SyntheticStation st = station(45.0, 100.0, Eigen::Vector3d::Zero());
  p.process(tool.frame(st, 10.0, tool.now_ns() + 10'000'000));
  p.request_survey(std::numeric_limits<double>::quiet_NaN());
  const ProcessedFrame out = p.process(tool.frame(st, 10.0, tool.now_ns() + 10'000'000));
  ASSERT_TRUE(out.station_survey);
  const StationSurvey& s = p.last_station_survey();
  EXPECT_FALSE(s.qc.pass());
  EXPECT_FALSE(s.qc.dip.pass);
  EXPECT_NEAR(s.qc.dip.error(), -0.5, 0.1);
  EXPECT_TRUE(s.qc.field.pass);
  EXPECT_EQ(s.model, CorrectionModel::none);
  EXPECT_TRUE(std::isnan(s.azimuth_vector_deg));
}

}  // namespace
}  // namespace mwd
