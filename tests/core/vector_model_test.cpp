#include "core/vector_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/survey.hpp"
#include "tests/support/synthetic_tool.hpp"
#include "tools/mwdctl/paper_table1.hpp"

namespace mwd {
namespace {

// mwd-sim's default noise: 0.5 mg per accelerometer axis, 20 nT per fluxgate axis.
constexpr double kGravityNoise = 0.5e-3;
constexpr double kFieldNoise = 20.0;
constexpr int kFramesPerRotation = 360;

const EarthField kTrueField{50000.0, 60.0};
const Eigen::Vector3d kTrueBias(4000.0, 6200.0, 2000.0);

struct StationPose {
  double inclination_deg;
  double azimuth_deg;
};

// Eight stations away from the calibration sweep, one of them near vertical.
// (At I = 15 the noise alone, with the true bias, already reaches 0.5 deg in
// some frames, so the lowest non-vertical station here is at 20.)
const StationPose kOtherStations[] = {{3.0, 120.0}, {20.0, 200.0}, {30.0, 300.0},  {45.0, 10.0},
                                      {60.0, 75.0}, {75.0, 250.0}, {110.0, 160.0}, {135.0, 330.0}};

VectorSweep make_sweep(test::SyntheticTool& tool, StationPose pose) {
  test::SyntheticStation st;
  st.inclination_deg = pose.inclination_deg;
  st.azimuth_deg = pose.azimuth_deg;
  st.field = kTrueField;
  st.interference.bias = kTrueBias;
  st.gravity_noise = kGravityNoise;
  st.field_noise = kFieldNoise;
  VectorSweep sweep;
  for (const Frame& f : tool.rotation(st, kFramesPerRotation, 0.37)) sweep.frames.push_back({f.g, f.h});
  return sweep;
}

struct CarryErrors {
  double worst_vs_true_bias_deg = 0.0;    // every station, against the true-bias correction
  double worst_frame_vs_truth_deg = 0.0;  // stations at I >= 15
  double worst_mean_vs_truth_deg = 0.0;   // stations at I >= 15
};

// Applies an estimated bias at the other stations and measures the azimuth errors.
CarryErrors carry_to_other_stations(const Eigen::Vector3d& bias, std::uint32_t seed) {
  test::SyntheticTool tool(seed);
  CarryErrors e;
  for (const StationPose& pose : kOtherStations) {
    const VectorSweep sweep = make_sweep(tool, pose);
    CircularMean mean;
    double station_worst = 0.0, station_worst_true_bias = 0.0;
    for (const VectorFrame& f : sweep.frames) {
      const double corrected = vector_corrected_azimuth_deg(f.g, f.h, bias);
      const double with_true_bias = vector_corrected_azimuth_deg(f.g, f.h, kTrueBias);
      e.worst_vs_true_bias_deg = std::max(e.worst_vs_true_bias_deg, std::abs(angle_diff(corrected, with_true_bias)));
      mean.add(corrected);
      station_worst = std::max(station_worst, std::abs(angle_diff(corrected, pose.azimuth_deg)));
      station_worst_true_bias =
          std::max(station_worst_true_bias, std::abs(angle_diff(with_true_bias, pose.azimuth_deg)));
      if (pose.inclination_deg >= 15.0)
        e.worst_frame_vs_truth_deg =
            std::max(e.worst_frame_vs_truth_deg, std::abs(angle_diff(corrected, pose.azimuth_deg)));
    }
    std::printf("  I %5.1f A %5.1f: worst frame %.3f deg (true-bias correction %.3f), mean error %.4f deg\n",
                pose.inclination_deg, pose.azimuth_deg, station_worst, station_worst_true_bias,
                angle_diff(mean.mean_deg(), pose.azimuth_deg));
    if (pose.inclination_deg >= 15.0)
      e.worst_mean_vs_truth_deg =
          std::max(e.worst_mean_vs_truth_deg, std::abs(angle_diff(mean.mean_deg(), pose.azimuth_deg)));
  }
  std::printf(
      "carried: worst vs true-bias correction %.4f deg, worst frame vs truth (I>=15) %.4f deg, "
      "worst station mean %.4f deg\n",
      e.worst_vs_true_bias_deg, e.worst_frame_vs_truth_deg, e.worst_mean_vs_truth_deg);
  return e;
}

void print_fit(const char* label, const VectorFit& fit) {
  std::printf("%s: bias (%.2f, %.2f, %.2f) sigma (%.3g, %.3g, %.3g), rms %.3g, %d iterations, weak %d\n", label,
              fit.bias.x(), fit.bias.y(), fit.bias.z(), fit.bias_sigma.x(), fit.bias_sigma.y(), fit.bias_sigma.z(),
              fit.residual_rms, fit.iterations, fit.weak ? 1 : 0);
  for (const VectorStationResult& st : fit.stations)
    std::printf("  station: I %.3f A %.4f sigma %.4g deg (%zu frames)\n", st.inclination_deg, st.azimuth_deg,
                st.azimuth_sigma_deg, st.frames);
  if (fit.weak) std::printf("  reason: %s\n", fit.reason.c_str());
}

TEST(VectorModel, NoiselessSweepRecoversBiasAndAzimuthExactly) {
  std::vector<VectorSweep> sweeps(1);
  for (int i = 0; i < 36; ++i) {
    const SensorReadings r =
        ideal_readings({70.0, 123.0, 10.0 * i}, kTrueField, {kTrueBias, Eigen::Matrix3d::Identity()});
    sweeps[0].frames.push_back({r.g, r.h});
  }
  const VectorFit fit = fit_vector_model(sweeps, kTrueField);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_LT((fit.bias - kTrueBias).norm(), 1e-6);
  EXPECT_NEAR(angle_diff(fit.stations[0].azimuth_deg, 123.0), 0.0, 1e-8);
  EXPECT_NEAR(fit.stations[0].inclination_deg, 70.0, 1e-9);
  EXPECT_LT(fit.residual_rms, 1e-6);
}

TEST(VectorModel, OneSweepAtNinetyThirtyRecoversBiasAndCarriesToOtherStations) {
  test::SyntheticTool tool(11);
  const std::vector<VectorSweep> sweeps{make_sweep(tool, {90.0, 30.0})};
  const VectorFit fit = fit_vector_model(sweeps, kTrueField);
  print_fit("exact reference", fit);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_FALSE(fit.weak) << fit.reason;
  const double bias_error = (fit.bias - kTrueBias).cwiseAbs().maxCoeff();
  std::printf("bias error (largest component) %.3f nT\n", bias_error);
  EXPECT_LT(bias_error, 50.0);
  EXPECT_NEAR(angle_diff(fit.stations[0].azimuth_deg, 30.0), 0.0, 0.05);
  // Per axis: 20 nT of fluxgate noise plus the accelerometer noise seen through
  // the attitude (0.5 mg of 50000 nT is 25 nT, about 17 nT per axis on average).
  EXPECT_GT(fit.residual_rms, kFieldNoise);
  EXPECT_LT(fit.residual_rms, 35.0);
  EXPECT_LT(fit.bias_sigma.maxCoeff(), 20.0);
  RecordProperty("bias_error_nt", std::to_string(bias_error));

  const CarryErrors e = carry_to_other_stations(fit.bias, 12);
  EXPECT_LT(e.worst_vs_true_bias_deg, 0.1);
  EXPECT_LT(e.worst_frame_vs_truth_deg, 0.5);
  EXPECT_LT(e.worst_mean_vs_truth_deg, 0.15);
}

TEST(VectorModel, ReferenceErrorsOfWmmSizeStayWithinBounds) {
  test::SyntheticTool tool(21);
  const std::vector<VectorSweep> sweeps{make_sweep(tool, {90.0, 30.0})};
  const EarthField wrong_reference{kTrueField.total + 150.0, kTrueField.dip_deg + 0.22};
  const VectorFit fit = fit_vector_model(sweeps, wrong_reference);
  print_fit("WMM-size reference error", fit);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_FALSE(fit.weak) << fit.reason;
  const CarryErrors e = carry_to_other_stations(fit.bias, 22);
  EXPECT_LT(e.worst_frame_vs_truth_deg, 0.7);
  EXPECT_LT(e.worst_mean_vs_truth_deg, 0.4);
}

TEST(VectorModel, HorizontalEastWestSweepIsTheNoGoZone) {
  test::SyntheticTool tool(31);
  const std::vector<VectorSweep> east_west{make_sweep(tool, {90.0, 90.0})};
  const VectorFit weak = fit_vector_model(east_west, kTrueField);
  print_fit("I=90 A=90", weak);
  ASSERT_TRUE(weak.ok()) << to_string(weak.status);
  EXPECT_TRUE(weak.weak);
  EXPECT_FALSE(weak.usable());
  EXPECT_GT(weak.bias_sigma.z(), VectorModelLimits{}.max_bias_sigma_nt);
  EXPECT_NE(weak.reason.find("bz (axial)"), std::string::npos) << weak.reason;
  EXPECT_NE(weak.reason.find("no-go"), std::string::npos) << weak.reason;

  const std::vector<VectorSweep> north_east{make_sweep(tool, {90.0, 30.0})};
  const VectorFit good = fit_vector_model(north_east, kTrueField);
  print_fit("I=90 A=30", good);
  ASSERT_TRUE(good.ok());
  EXPECT_FALSE(good.weak) << good.reason;
  EXPECT_LT(good.bias_sigma.z(), 20.0);
  EXPECT_GT(weak.bias_sigma.z(), 100.0 * good.bias_sigma.z());
  // Away from the zone the axial sigma is what the geometry predicts: at I = 90
  // hz = Bh cos A + bz, and A comes from hx, hy, so sigma_bz = sigma / (sqrt(n) cos A).
  const double per_axis_sigma =
      good.residual_rms * std::sqrt(3.0 * kFramesPerRotation / (3.0 * kFramesPerRotation - 4.0));
  EXPECT_NEAR(good.bias_sigma.z(), per_axis_sigma / (std::sqrt(kFramesPerRotation) * std::cos(deg_to_rad(30.0))),
              0.1 * good.bias_sigma.z());
  RecordProperty("axial_sigma_no_go_nt", std::to_string(weak.bias_sigma.z()));
  RecordProperty("axial_sigma_good_nt", std::to_string(good.bias_sigma.z()));
}

// The weak flag must not hinge on where the noise put the azimuth estimate
// (the linearised sigma at I = 90, A = 90 swings with it): every seed is flagged.
TEST(VectorModel, NoGoZoneIsFlaggedWhateverTheNoise) {
  double smallest_axial_sigma = std::numeric_limits<double>::infinity();
  for (std::uint32_t seed = 100; seed < 150; ++seed) {
    test::SyntheticTool tool(seed);
    const std::vector<VectorSweep> east_west{make_sweep(tool, {90.0, 90.0})};
    const VectorFit fit = fit_vector_model(east_west, kTrueField);
    ASSERT_TRUE(fit.ok()) << "seed " << seed << ": " << to_string(fit.status) << " after " << fit.iterations;
    EXPECT_TRUE(fit.weak) << "seed " << seed << ": bz sigma " << fit.bias_sigma.z();
    smallest_axial_sigma = std::min(smallest_axial_sigma, fit.bias_sigma.z());

    test::SyntheticTool control_tool(seed);
    const std::vector<VectorSweep> north_east{make_sweep(control_tool, {90.0, 30.0})};
    EXPECT_FALSE(fit_vector_model(north_east, kTrueField).weak) << seed;
  }
  std::printf("smallest axial sigma over 50 seeds at I=90 A=90: %.0f nT\n", smallest_axial_sigma);
}

TEST(VectorModel, SecondSweepAtAnotherInclinationLiftsTheNoGoZone) {
  test::SyntheticTool tool(41);
  const std::vector<VectorSweep> sweeps{make_sweep(tool, {90.0, 90.0}), make_sweep(tool, {60.0, 30.0})};
  const VectorFit fit = fit_vector_model(sweeps, kTrueField);
  print_fit("I=90 A=90 + I=60 A=30", fit);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_FALSE(fit.weak) << fit.reason;
  ASSERT_EQ(fit.stations.size(), 2u);
  EXPECT_NEAR(angle_diff(fit.stations[0].azimuth_deg, 90.0), 0.0, 0.1);
  EXPECT_NEAR(angle_diff(fit.stations[1].azimuth_deg, 30.0), 0.0, 0.1);
  EXPECT_LT((fit.bias - kTrueBias).cwiseAbs().maxCoeff(), 50.0);
  const CarryErrors e = carry_to_other_stations(fit.bias, 42);
  EXPECT_LT(e.worst_frame_vs_truth_deg, 0.5);
}

TEST(VectorModel, SigmaLimitsAreTheOnesGiven) {
  test::SyntheticTool tool(51);
  const std::vector<VectorSweep> sweeps{make_sweep(tool, {90.0, 30.0})};
  VectorModelLimits strict;
  strict.max_bias_sigma_nt = 1e-3;
  const VectorFit fit = fit_vector_model(sweeps, kTrueField, strict);
  ASSERT_TRUE(fit.ok());
  EXPECT_TRUE(fit.weak);
  EXPECT_NE(fit.reason.find("exceeds the limit"), std::string::npos) << fit.reason;
}

// The paper's experiment 2 (raw counts), with experiment 1's mean field as the
// reference and no reference azimuth.
TEST(VectorModel, PaperExperimentTwo) {
  std::vector<VectorSweep> sweeps(1);
  for (const tools::PaperTable1Row& r : tools::read_paper_table1(std::string(MWD_DATA_DIR) + "/paper/paper_table1.csv"))
    if (r.experiment == 2) sweeps[0].frames.push_back({r.g, r.h});
  ASSERT_EQ(sweeps[0].frames.size(), 12u);
  const VectorFit fit = fit_vector_model(sweeps, {371.27, 70.23});
  print_fit("paper experiment 2 (counts)", fit);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_NEAR(fit.bias.x(), 28.9, 0.5);
  EXPECT_NEAR(fit.bias.y(), 45.7, 0.5);
  EXPECT_NEAR(fit.bias.z(), 17.9, 0.5);
  EXPECT_NEAR(fit.stations[0].azimuth_deg, 32.85, 0.1);
  RecordProperty("bias_counts", std::to_string(fit.bias.x()) + "," + std::to_string(fit.bias.y()) + "," +
                                    std::to_string(fit.bias.z()));
  RecordProperty("azimuth_deg", std::to_string(fit.stations[0].azimuth_deg));
}

TEST(VectorModel, RefusesBadInput) {
  const EarthField field = kTrueField;
  EXPECT_EQ(fit_vector_model({}, field).status, VectorFitStatus::no_sweeps);
  std::vector<VectorSweep> sweeps(1);
  EXPECT_EQ(fit_vector_model(sweeps, field).status, VectorFitStatus::no_sweeps);
  const SensorReadings r = ideal_readings({45.0, 10.0, 0.0}, field);
  sweeps[0].frames.push_back({r.g, r.h});
  EXPECT_EQ(fit_vector_model(sweeps, field).status, VectorFitStatus::too_few_frames);
  sweeps[0].frames.push_back({r.g, r.h});
  EXPECT_EQ(fit_vector_model(sweeps, {0.0, 60.0}).status, VectorFitStatus::non_finite_input);
  EXPECT_EQ(fit_vector_model(sweeps, {50000.0, 90.0}).status, VectorFitStatus::non_finite_input);
  sweeps[0].frames.push_back({Eigen::Vector3d::Zero(), r.h});
  EXPECT_EQ(fit_vector_model(sweeps, field).status, VectorFitStatus::gravity_zero);
  sweeps[0].frames.back().g = Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  EXPECT_EQ(fit_vector_model(sweeps, field).status, VectorFitStatus::non_finite_input);
}

TEST(VectorModel, CorrectedAzimuthRemovesTheBias) {
  const MagneticInterference interference{kTrueBias, Eigen::Matrix3d::Identity()};
  for (double tf = 0.0; tf < 360.0; tf += 45.0) {
    const SensorReadings r = ideal_readings({50.0, 222.0, tf}, kTrueField, interference);
    EXPECT_NEAR(angle_diff(vector_corrected_azimuth_deg(r.g, r.h, kTrueBias), 222.0), 0.0, 1e-9);
    EXPECT_GT(std::abs(angle_diff(compute_survey(r.g, r.h).azimuth_deg, 222.0)), 1.0);
  }
}

}  // namespace
}  // namespace mwd
