#include "core/trig_polynomial.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/angles.hpp"

namespace mwd {
namespace {

TrigPolynomial known_order3() {
  TrigPolynomial p;
  p.order = 3;
  p.coefficients = {6.9, 17.4, 10.5, 1.0, 1.44, -0.08, 0.03};
  return p;
}

TEST(TrigPolynomial, EvaluatesTheSeriesWithHalfA0) {
  const TrigPolynomial p = known_order3();
  for (double phi = -90; phi < 400; phi += 17) {
    const double r = deg_to_rad(phi);
    double expect = p.a0() / 2;
    for (int k = 1; k <= 3; ++k) expect += p.a(k) * std::cos(k * r) + p.b(k) * std::sin(k * r);
    EXPECT_NEAR(p.evaluate_deg(phi), expect, 1e-12);
  }
  EXPECT_EQ(TrigPolynomial{}.evaluate_deg(10.0), 0.0);
}

TEST(TrigFit, RecoversKnownCoefficientsFromTwelveSectors) {
  const TrigPolynomial truth = known_order3();
  std::vector<double> phi, delta;
  for (int i = 0; i < 12; ++i) {
    phi.push_back(30.0 * i);
    delta.push_back(truth.evaluate_deg(30.0 * i));
  }
  const TrigFit fit = fit_trig_polynomial(phi, delta, 3);
  ASSERT_TRUE(fit.ok()) << to_string(fit.status);
  EXPECT_EQ(fit.rank, 7);
  EXPECT_NEAR(fit.condition, std::sqrt(2.0), 1e-9);  // a0/2 column against unit harmonics
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(fit.polynomial.coefficients[i], truth.coefficients[i], 1e-12);
  EXPECT_LT(fit.residual_max_abs, 1e-12);
}

TEST(TrigFit, EveryOrderUpToSix) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int order = 1; order <= 6; ++order) {
    TrigPolynomial truth;
    truth.order = order;
    for (int i = 0; i < 2 * order + 1; ++i) truth.coefficients[i] = u(rng);
    std::vector<double> phi, delta;
    for (int i = 0; i < 2000; ++i) {  // also exercises the large (heap) path
      phi.push_back(i * 0.18 + 3.0);
      delta.push_back(truth.evaluate_deg(phi.back()));
    }
    const TrigFit fit = fit_trig_polynomial(phi, delta, order);
    ASSERT_TRUE(fit.ok()) << order;
    EXPECT_EQ(fit.rank, 2 * order + 1);
    for (int i = 0; i < 2 * order + 1; ++i)
      EXPECT_NEAR(fit.polynomial.coefficients[i], truth.coefficients[i], 1e-9) << order << " " << i;
  }
}

TEST(TrigFit, ResidualStatisticsAreOfTheFit) {
  // delta = 1 + 0.5 * cos(4 phi): order 3 cannot express cos 4phi on 24 points.
  std::vector<double> phi, delta;
  for (int i = 0; i < 24; ++i) {
    phi.push_back(15.0 * i);
    delta.push_back(1.0 + 0.5 * std::cos(4 * deg_to_rad(15.0 * i)));
  }
  const TrigFit fit = fit_trig_polynomial(phi, delta, 3);
  ASSERT_TRUE(fit.ok());
  EXPECT_NEAR(fit.polynomial.a0(), 2.0, 1e-12);
  EXPECT_NEAR(fit.residual_max_abs, 0.5, 1e-12);
  EXPECT_NEAR(fit.residual_rms, 0.5 / std::sqrt(2.0), 1e-12);
}

TEST(TrigFit, RefusesTooFewDistinctAngles) {
  // 12 rows but only 6 distinct angles (each twice, one of them as 0 and 360).
  std::vector<double> phi, delta;
  for (int i = 0; i < 6; ++i) {
    phi.push_back(60.0 * i);
    phi.push_back(60.0 * i + (i == 0 ? 360.0 : 0.0));
    delta.push_back(i);
    delta.push_back(i);
  }
  const TrigFit fit = fit_trig_polynomial(phi, delta, 3);
  EXPECT_EQ(fit.status, TrigFitStatus::too_few_angles);
  EXPECT_EQ(fit.distinct_angles, 6);
  EXPECT_EQ(fit.rank, 6);
  EXPECT_FALSE(fit.ok());
  const TrigFit order2 = fit_trig_polynomial(phi, delta, 2);  // 5 coefficients: fine
  EXPECT_TRUE(order2.ok());
  EXPECT_EQ(fit_trig_polynomial(std::vector<double>{1, 2}, std::vector<double>{1, 2}, 3).status,
            TrigFitStatus::too_few_angles);
}

TEST(TrigFit, RefusesIllConditionedDesigns) {
  // Seven distinct angles bunched within 3 degrees: determined in exact
  // arithmetic, useless in practice.
  std::vector<double> phi, delta;
  for (int i = 0; i < 7; ++i) {
    phi.push_back(30.0 + 0.5 * i);
    delta.push_back(0.1 * i);
  }
  const TrigFit fit = fit_trig_polynomial(phi, delta, 3);
  EXPECT_TRUE(fit.status == TrigFitStatus::ill_conditioned || fit.status == TrigFitStatus::rank_deficient);
  EXPECT_GT(fit.condition, 1e3);
  TrigFitLimits loose;
  loose.max_condition = 1e20;
  loose.rank_tolerance = 1e-16;
  EXPECT_EQ(fit_trig_polynomial(phi, delta, 1, loose).status, TrigFitStatus::ok);
  // Half a rotation: well determined for order 1 but the limit is named and honoured.
  std::vector<double> half, d2;
  for (int i = 0; i < 7; ++i) {
    half.push_back(i * 30.0);
    d2.push_back(i);
  }
  TrigFitLimits strict;
  strict.max_condition = 1.5;
  const TrigFit f2 = fit_trig_polynomial(half, d2, 3, strict);
  EXPECT_EQ(f2.status, TrigFitStatus::ill_conditioned);
  EXPECT_GT(f2.condition, 1.5);
}

TEST(TrigFit, RefusesBadArguments) {
  const std::vector<double> a{0, 30, 60, 90, 120, 150, 180, 210};
  std::vector<double> d(a.size(), 1.0);
  EXPECT_EQ(fit_trig_polynomial(a, d, 0).status, TrigFitStatus::bad_order);
  EXPECT_EQ(fit_trig_polynomial(a, d, 7).status, TrigFitStatus::bad_order);
  EXPECT_EQ(fit_trig_polynomial(a, std::vector<double>(3, 1.0), 3).status, TrigFitStatus::size_mismatch);
  d[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fit_trig_polynomial(a, d, 3).status, TrigFitStatus::non_finite_input);
  std::vector<double> a2 = a;
  a2[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fit_trig_polynomial(a2, std::vector<double>(a.size(), 1.0), 3).status, TrigFitStatus::non_finite_input);
}

}  // namespace
}  // namespace mwd
