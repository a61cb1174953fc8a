// When a correction applies: every combination of the rule's inputs, the
// cases where live frames and station surveys differ, and the frame
// processor following the rule for both.
#include "core/correction_rule.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "core/frame_processor.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

using M = CorrectionModel;
using R = CorrectionReason;
constexpr auto kLive = CorrectionSite::live_frame;
constexpr auto kSurvey = CorrectionSite::station_survey;

CorrectionChoice choose(FitStatus fit, bool fit_on_vector, bool vector_in_force, ReferenceMode mode,
                        CorrectionSite site) {
  return choose_correction({fit, fit_on_vector, vector_in_force, mode, site});
}

std::string describe(FitStatus fit, bool fit_on_vector, bool vector_in_force, ReferenceMode mode, CorrectionSite site) {
  return std::string(to_string(fit)) + (fit_on_vector ? ", fit on vector" : ", fit on raw") +
         (vector_in_force ? ", vector in force" : ", no vector") + ", mode " + to_string(mode) + ", " + to_string(site);
}

// One row per case that matters. "no fit" stands for no_fit, fitting and
// refused alike; "other" modes for fixed and sweep-mean alike (both checked
// below).
enum class Fit { active, stale, none };
struct Row {
  Fit fit;
  bool fit_on_vector;
  bool vector_in_force;
  bool vector_mode;
  CorrectionChoice live;
  CorrectionChoice survey;
};

constexpr Row kRows[] = {
    // fit active at its station
    {Fit::active,
     true,
     true,
     true,
     {M::vector_polynomial, R::fit_on_vector_at_station},
     {M::vector_polynomial, R::fit_on_vector_at_station}},
    {Fit::active,
     true,
     true,
     false,
     {M::vector_polynomial, R::fit_on_vector_at_station},
     {M::vector_polynomial, R::fit_on_vector_at_station}},
    {Fit::active,
     true,
     false,
     true,
     {M::polynomial, R::fit_basis_not_in_force},
     {M::polynomial, R::fit_basis_not_in_force}},
    {Fit::active,
     true,
     false,
     false,
     {M::polynomial, R::fit_basis_not_in_force},
     {M::polynomial, R::fit_basis_not_in_force}},
    {Fit::active,
     false,
     true,
     true,
     {M::vector, R::vector_mode_over_raw_fit},
     {M::polynomial, R::fit_at_station}},  // differ
    {Fit::active, false, true, false, {M::polynomial, R::fit_at_station}, {M::polynomial, R::fit_at_station}},
    {Fit::active, false, false, true, {M::polynomial, R::fit_at_station}, {M::polynomial, R::fit_at_station}},
    {Fit::active, false, false, false, {M::polynomial, R::fit_at_station}, {M::polynomial, R::fit_at_station}},
    // fit stale: the tool has left its station
    {Fit::stale, true, true, true, {M::vector, R::stale_fit_on_vector}, {M::vector, R::stale_fit_on_vector}},
    {Fit::stale, true, true, false, {M::vector, R::stale_fit_on_vector}, {M::vector, R::stale_fit_on_vector}},
    {Fit::stale, true, false, true, {M::polynomial, R::stale_fit_kept}, {M::none, R::stale_fit_dropped}},   // differ
    {Fit::stale, true, false, false, {M::polynomial, R::stale_fit_kept}, {M::none, R::stale_fit_dropped}},  // differ
    {Fit::stale,
     false,
     true,
     true,
     {M::vector, R::vector_mode_over_raw_fit},
     {M::vector, R::stale_fit_dropped_for_vector}},
    {Fit::stale,
     false,
     true,
     false,
     {M::polynomial, R::stale_fit_kept},
     {M::vector, R::stale_fit_dropped_for_vector}},                                                          // differ
    {Fit::stale, false, false, true, {M::polynomial, R::stale_fit_kept}, {M::none, R::stale_fit_dropped}},   // differ
    {Fit::stale, false, false, false, {M::polynomial, R::stale_fit_kept}, {M::none, R::stale_fit_dropped}},  // differ
    // no fit in force (whatever fit_on_vector says: there is no fit)
    {Fit::none, false, true, true, {M::vector, R::vector_mode_without_fit}, {M::vector, R::vector_without_fit}},
    {Fit::none, false, true, false, {M::none, R::vector_not_applied}, {M::vector, R::vector_without_fit}},  // differ
    {Fit::none, false, false, true, {M::none, R::no_correction}, {M::none, R::no_correction}},
    {Fit::none, false, false, false, {M::none, R::no_correction}, {M::none, R::no_correction}},
};

TEST(CorrectionRule, EveryCase) {
  int checked = 0;
  for (const Row& row : kRows) {
    std::vector<FitStatus> statuses;
    if (row.fit == Fit::active) statuses = {FitStatus::active};
    if (row.fit == Fit::stale) statuses = {FitStatus::stale};
    if (row.fit == Fit::none) statuses = {FitStatus::no_fit, FitStatus::fitting, FitStatus::refused};
    const std::vector<ReferenceMode> modes = row.vector_mode
                                                 ? std::vector{ReferenceMode::vector}
                                                 : std::vector{ReferenceMode::fixed, ReferenceMode::sweep_mean};
    const std::vector<bool> on_vector =
        row.fit == Fit::none ? std::vector{false, true} : std::vector{row.fit_on_vector};
    for (FitStatus status : statuses)
      for (ReferenceMode mode : modes)
        for (bool v : on_vector)
          for (const auto& [site, want] : {std::pair{kLive, row.live}, std::pair{kSurvey, row.survey}}) {
            const CorrectionChoice got = choose(status, v, row.vector_in_force, mode, site);
            const std::string what = describe(status, v, row.vector_in_force, mode, site);
            EXPECT_EQ(got.model, want.model) << what << ": " << to_string(got.model);
            EXPECT_EQ(got.reason, want.reason) << what << ": " << to_string(got.reason);
            ++checked;
          }
  }
  EXPECT_EQ(checked, 5 * 3 * 2 * 2 * 2) << "every status, mode, basis, vector and site";
}

// ---- where live frames and station surveys differ, one case each ------------

TEST(CorrectionRule, LiveFramesKeepAStaleFitSurveysDropIt) {
  // No vector model: the live frame keeps the stale polynomial (flagged
  // stale), the survey falls back to the raw azimuth.
  EXPECT_EQ(choose(FitStatus::stale, false, false, ReferenceMode::fixed, kLive).model, M::polynomial);
  EXPECT_EQ(choose(FitStatus::stale, false, false, ReferenceMode::fixed, kSurvey).model, M::none);
  // With one (not in vector mode): the survey takes the vector model instead.
  EXPECT_EQ(choose(FitStatus::stale, false, true, ReferenceMode::sweep_mean, kLive).model, M::polynomial);
  EXPECT_EQ(choose(FitStatus::stale, false, true, ReferenceMode::sweep_mean, kSurvey).model, M::vector);
}

TEST(CorrectionRule, InVectorModeLiveFramesPutTheVectorModelOverARawFitSurveysKeepTheFit) {
  EXPECT_EQ(choose(FitStatus::active, false, true, ReferenceMode::vector, kLive).model, M::vector);
  EXPECT_EQ(choose(FitStatus::active, false, true, ReferenceMode::vector, kSurvey).model, M::polynomial);
}

TEST(CorrectionRule, WithoutAFitSurveysUseTheVectorModelInEveryModeLiveFramesOnlyInVectorMode) {
  for (ReferenceMode mode : {ReferenceMode::fixed, ReferenceMode::sweep_mean})
    for (FitStatus s : {FitStatus::no_fit, FitStatus::fitting, FitStatus::refused}) {
      EXPECT_EQ(choose(s, false, true, mode, kLive).model, M::none) << to_string(mode) << " " << to_string(s);
      EXPECT_EQ(choose(s, false, true, mode, kSurvey).model, M::vector) << to_string(mode) << " " << to_string(s);
    }
  EXPECT_EQ(choose(FitStatus::no_fit, false, true, ReferenceMode::vector, kLive).model, M::vector);
}

TEST(CorrectionRule, AStaleFitMadeOnTheVectorModelGivesWayToItEverywhere) {
  for (CorrectionSite site : {kLive, kSurvey})
    for (ReferenceMode mode : {ReferenceMode::fixed, ReferenceMode::sweep_mean, ReferenceMode::vector})
      EXPECT_EQ(choose(FitStatus::stale, true, true, mode, site).model, M::vector) << to_string(site);
}

TEST(CorrectionRule, TheFitAppliesOnTheVectorModelOnlyWithItsBasisInForce) {
  EXPECT_TRUE(fit_applies_on_vector({FitStatus::active, true, true, ReferenceMode::fixed, kLive}));
  EXPECT_TRUE(fit_applies_on_vector({FitStatus::stale, true, true, ReferenceMode::fixed, kLive}));
  EXPECT_FALSE(fit_applies_on_vector({FitStatus::active, true, false, ReferenceMode::fixed, kLive}));
  EXPECT_FALSE(fit_applies_on_vector({FitStatus::active, false, true, ReferenceMode::fixed, kLive}));
  EXPECT_FALSE(fit_applies_on_vector({FitStatus::refused, true, true, ReferenceMode::fixed, kLive}));
  EXPECT_FALSE(fit_applies_on_vector({FitStatus::no_fit, true, true, ReferenceMode::fixed, kLive}));
}

TEST(CorrectionRule, NamesEveryReasonAndSite) {
  for (int r = 0; r <= static_cast<int>(R::vector_not_applied); ++r)
    EXPECT_STRNE(to_string(static_cast<R>(r)), "unknown") << r;
  EXPECT_STREQ(to_string(kLive), "live frame");
  EXPECT_STREQ(to_string(kSurvey), "station survey");
}

// ---- the frame processor follows the rule for both ---------------------------

using test::SyntheticStation;
using test::SyntheticTool;

SyntheticStation station(double az) {
  SyntheticStation s;
  s.inclination_deg = 90.0;
  s.azimuth_deg = az;
  s.field = {50000.0, 60.0};
  s.interference.bias = Eigen::Vector3d(600.0, -900.0, 400.0);
  s.gravity_noise = 0.0005;
  s.field_noise = 20.0;
  return s;
}

// A fit made at A 30, then the tool slides (toolface still) to A 60 and a
// survey is asked for: the live frame keeps the stale polynomial, the
// survey reports the raw azimuth.
TEST(CorrectionRule, FrameProcessorAppliesItToFramesAndSurveys) {
  ProcessorConfig c;
  c.reference_mode = ReferenceMode::fixed;
  c.reference_azimuth_deg = 30.0;
  c.station.window_frames = 36;
  SyntheticTool tool(9);
  FrameProcessor p(c);
  for (const Frame& f : tool.rotation(station(30.0), 360)) p.process(f);
  ASSERT_EQ(p.fit_status(), FitStatus::active);

  // At the station the two agree: the polynomial.
  p.request_survey(100.0);
  ProcessedFrame out;
  for (int i = 0; i < 300 && !out.station_survey; ++i)
    out = p.process(tool.frame(station(30.0), 45.0, tool.now_ns() + 10'000'000));
  ASSERT_TRUE(out.station_survey);
  EXPECT_EQ(out.model, M::polynomial);
  EXPECT_EQ(p.last_station_survey().model, M::polynomial);
  EXPECT_EQ(p.last_station_survey().fit_id, p.compensator().fit().id);

  for (int i = 0; i < 72; ++i) out = p.process(tool.frame(station(60.0), 45.0, tool.now_ns() + 10'000'000));
  ASSERT_EQ(p.fit_status(), FitStatus::stale);
  EXPECT_EQ(out.model, M::polynomial);
  EXPECT_TRUE(out.correction.stale);
  EXPECT_NE(out.correction.delta_deg, 0.0);

  p.request_survey(200.0);
  out = {};
  for (int i = 0; i < 300 && !out.station_survey; ++i)
    out = p.process(tool.frame(station(60.0), 45.0, tool.now_ns() + 10'000'000));
  ASSERT_TRUE(out.station_survey);
  EXPECT_EQ(out.model, M::polynomial);
  const StationSurvey& s = p.last_station_survey();
  EXPECT_EQ(s.model, M::none);
  EXPECT_EQ(s.fit_id, 0u);
  EXPECT_DOUBLE_EQ(s.azimuth_compensated_deg, s.azimuth_raw_deg);
}

}  // namespace
}  // namespace mwd
