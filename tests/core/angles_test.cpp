#include "core/angles.hpp"

#include <gtest/gtest.h>

namespace mwd {
namespace {

TEST(Angles, Wrap360IntoHalfOpenRange) {
  EXPECT_DOUBLE_EQ(wrap_360(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_360(360.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_360(-30.0), 330.0);
  EXPECT_DOUBLE_EQ(wrap_360(725.0), 5.0);
  EXPECT_LT(wrap_360(-1e-17), 360.0);  // must never return 360
  EXPECT_GE(wrap_360(-1e-17), 0.0);
}

TEST(Angles, Wrap180AndDifferenceTakeTheShortWay) {
  EXPECT_DOUBLE_EQ(wrap_180(190.0), -170.0);
  EXPECT_DOUBLE_EQ(wrap_180(-190.0), 170.0);
  EXPECT_DOUBLE_EQ(angle_diff(1.0, 359.0), 2.0);
  EXPECT_DOUBLE_EQ(angle_diff(359.0, 1.0), -2.0);
  EXPECT_DOUBLE_EQ(angle_diff(30.0, 30.0), 0.0);
}

TEST(Angles, CircularMeanAcrossNorth) {
  CircularMean m;
  m.add(350.0);
  m.add(10.0);
  EXPECT_NEAR(angle_diff(m.mean_deg(), 0.0), 0.0, 1e-12);
  EXPECT_NEAR(m.resultant_length(), std::cos(deg_to_rad(10.0)), 1e-12);
  // An arithmetic mean would say 180.
  EXPECT_GT(std::abs(angle_diff(m.mean_deg(), 180.0)), 170.0);
}

TEST(Angles, CircularMeanRemoveUndoesAdd) {
  CircularMean m;
  m.add(100.0);
  const double r = deg_to_rad(200.0);
  m.add_unit(std::cos(r), std::sin(r));
  m.remove_unit(std::cos(r), std::sin(r));
  EXPECT_EQ(m.count(), 1u);
  EXPECT_NEAR(m.mean_deg(), 100.0, 1e-12);
}

}  // namespace
}  // namespace mwd
