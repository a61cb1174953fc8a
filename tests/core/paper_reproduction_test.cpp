// Reproduces the seed paper's tables (METHOD.md items 1-5) through the same
// code path as `mwdctl fit`.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>

#include "core/angles.hpp"
#include "core/survey.hpp"
#include "tools/mwdctl/csv_table.hpp"
#include "tools/mwdctl/fit_command.hpp"

namespace mwd::tools {
namespace {

const std::string kData = MWD_DATA_DIR "/paper/";

std::vector<FitGroup> fit_paper(AngleSource angle, AzimuthSource azimuth) {
  FitOptions o;
  o.angle = angle;
  o.azimuth = azimuth;
  return run_fit(CsvTable::read_file(kData + "paper_table1.csv"), o);
}

// METHOD.md item 3: exact least-squares values.
constexpr std::array<std::array<double, 7>, 2> kExact{{
    {-1.33333, -0.22767, 1.16068, 0.16667, -0.43301, -0.08333, -0.08333},
    {6.91667, 17.37975, 10.49898, 1.00000, 1.44338, -0.08333, 0.00000},
}};

TEST(PaperReproduction, CoefficientsMatchTheExactLeastSquaresValues) {
  const auto groups = fit_paper(AngleSource::limb, AzimuthSource::column);
  ASSERT_EQ(groups.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    EXPECT_EQ(groups[e].experiment, static_cast<long>(e + 1));
    EXPECT_EQ(groups[e].fit.rank, 7);
    EXPECT_NEAR(groups[e].fit.condition, std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(groups[e].reference_azimuth_deg, 30.0, 1e-12);
    for (std::size_t i = 0; i < 7; ++i)
      EXPECT_NEAR(groups[e].fit.polynomial.coefficients[i], kExact[e][i], 1e-4) << e << " " << i;
  }
}

TEST(PaperReproduction, ResidualsAfterCorrection) {
  const auto g = fit_paper(AngleSource::limb, AzimuthSource::column);
  EXPECT_NEAR(g[0].after.max_abs_deg, 0.342, 0.002);
  EXPECT_NEAR(g[0].after.rms_deg, 0.182, 0.002);
  EXPECT_NEAR(g[1].after.max_abs_deg, 0.745, 0.002);
  EXPECT_NEAR(g[1].after.rms_deg, 0.406, 0.002);
  EXPECT_NEAR(g[1].before.max_abs_deg, 25.0, 1e-9);
  EXPECT_NEAR(g[1].before.rms_deg, 14.83, 0.005);
}

struct PrintedRow {
  double delta_fit;
};

std::map<std::pair<long, long>, double> printed_delta_fit() {
  const CsvTable t = CsvTable::read_file(kData + "paper_table2.csv");
  std::map<std::pair<long, long>, double> out;
  for (std::size_t r = 0; r < t.rows(); ++r)
    out[{static_cast<long>(t.number(r, "experiment")), static_cast<long>(t.number(r, "limb_deg"))}] =
        t.number(r, "delta_fit_deg");
  return out;
}

TEST(PaperReproduction, PrintedDeltaFitColumns) {
  const auto groups = fit_paper(AngleSource::limb, AzimuthSource::column);
  const auto printed = printed_delta_fit();
  const CsvTable t3 = CsvTable::read_file(kData + "paper_table3.csv");
  ASSERT_EQ(printed.size(), 24u);
  for (const FitGroup& g : groups) {
    const long e = *g.experiment;
    double printed_a0 = 0.0;
    for (std::size_t r = 0; r < t3.rows(); ++r)
      if (t3.number(r, "experiment") == static_cast<double>(e)) printed_a0 = t3.number(r, "a0");
    TrigPolynomial with_printed_a0 = g.fit.polynomial;
    with_printed_a0.coefficients[0] = printed_a0;
    double worst_ls = 0.0, worst_printed_a0 = 0.0;
    for (const FitRow& row : g.rows) {
      const double p = printed.at({e, std::lround(row.angle_deg)});
      worst_ls = std::max(worst_ls, std::abs(row.delta_fit_deg - p));
      worst_printed_a0 = std::max(worst_printed_a0, std::abs(with_printed_a0.evaluate_deg(row.angle_deg) - p));
    }
    if (e == 1) {
      EXPECT_LT(worst_ls, 0.03);
    }
    EXPECT_LT(worst_printed_a0, 0.001) << "experiment " << e;
  }
}

TEST(PaperReproduction, RawReadingsGiveThePrintedAnglesWithinTheirRounding) {
  const CsvTable t = CsvTable::read_file(kData + "paper_table1.csv");
  double worst_az = 0.0, worst_tf = 0.0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const Survey s = compute_survey({t.number(r, "gx"), t.number(r, "gy"), t.number(r, "gz")},
                                    {t.number(r, "hx"), t.number(r, "hy"), t.number(r, "hz")});
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s.toolface_kind, ToolfaceKind::gravity);
    const double daz = std::abs(angle_diff(s.azimuth_deg, t.number(r, "alpha_raw_deg")));
    const double dtf = std::abs(angle_diff(s.gravity_toolface_deg, t.number(r, "limb_deg")));
    EXPECT_LT(daz, 2.2) << "line " << t.line_of(r);
    EXPECT_LT(dtf, 2.0) << "line " << t.line_of(r);
    worst_az = std::max(worst_az, daz);
    worst_tf = std::max(worst_tf, dtf);
  }
  EXPECT_NEAR(worst_az, 2.13, 0.01);
  EXPECT_NEAR(worst_tf, 1.88, 0.01);
}

TEST(PaperReproduction, DefaultsFitComputedToolfaceAndAzimuth) {
  const auto g = fit_paper(AngleSource::toolface, AzimuthSource::computed);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_NEAR(g[1].after.max_abs_deg, 0.425, 0.01);
  EXPECT_NEAR(g[1].after.rms_deg, 0.256, 0.01);
}

// The paper's own trap: delta as a function of alpha' (the text's literal
// reading) cannot be determined on experiment 1.
TEST(PaperReproduction, FittingAgainstAzimuthIsRefused) {
  FitOptions o;
  o.angle = AngleSource::azimuth;
  const CsvTable t = CsvTable::read_file(kData + "paper_table1.csv");
  for (AzimuthSource source : {AzimuthSource::column, AzimuthSource::computed}) {
    o.azimuth = source;
    try {
      run_fit(t, o);
      FAIL() << "fit against alpha' was accepted";
    } catch (const FitError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("experiment 1"), std::string::npos) << msg;
      if (source == AzimuthSource::column) {
        EXPECT_NE(msg.find("rank 6"), std::string::npos) << msg;
        EXPECT_NE(msg.find("6 distinct angles"), std::string::npos) << msg;
      } else {
        EXPECT_NE(msg.find("condition"), std::string::npos) << msg;
      }
    }
  }
  // The computed design's condition number itself (METHOD.md: about 2e13).
  std::vector<double> az, delta;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.number(r, "experiment") != 1) continue;
    const Survey s = compute_survey({t.number(r, "gx"), t.number(r, "gy"), t.number(r, "gz")},
                                    {t.number(r, "hx"), t.number(r, "hy"), t.number(r, "hz")});
    az.push_back(s.azimuth_deg);
    delta.push_back(angle_diff(30.0, s.azimuth_deg));
  }
  const TrigFit f = fit_trig_polynomial(az, delta, 3);
  EXPECT_EQ(f.status, TrigFitStatus::ill_conditioned);
  EXPECT_EQ(f.rank, 7);
  EXPECT_GT(f.condition, 5e12);
  EXPECT_LT(f.condition, 1e14);
}

}  // namespace
}  // namespace mwd::tools
