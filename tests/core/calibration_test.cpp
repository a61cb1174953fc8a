#include "core/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"
#include "core/survey.hpp"

namespace mwd {
namespace {

TEST(AxisMap, IdentityByDefault) {
  const AxisMap m;
  EXPECT_EQ(m.apply({1, 2, 3}), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.to_string(), "[+x, +y, +z]");
}

TEST(AxisMap, PermutesAndFlips) {
  const AxisMap m = AxisMap::parse({"+y", "-x", "z"});
  EXPECT_EQ(m.apply({1, 2, 3}), Eigen::Vector3d(2, -1, 3));
  EXPECT_EQ(m.to_string(), "[+y, -x, +z]");
}

TEST(AxisMap, RejectsUnknownAndRepeatedAxes) {
  EXPECT_THROW(AxisMap::parse({"+q", "y", "z"}), std::invalid_argument);
  EXPECT_THROW(AxisMap::parse({"x", "", "z"}), std::invalid_argument);
  EXPECT_THROW(AxisMap::parse({"+x", "-x", "z"}), std::invalid_argument);
  EXPECT_THROW(AxisMap::parse({"xx", "y", "z"}), std::invalid_argument);
  try {
    AxisMap::parse({"x", "y", "x"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tool z"), std::string::npos) << e.what();
  }
}

// A tool built in the ISCWSA frame (x lateral left, y high side) read
// through the documented map gives the same survey as the paper's frame.
TEST(AxisMap, IscwsaToolMapsToPaperFrame) {
  const AxisMap iscwsa = AxisMap::parse({"+y", "-x", "+z"});
  for (double tf = 0; tf < 360; tf += 15) {
    const SensorReadings paper = ideal_readings({60.0, 123.0, tf}, {50000.0, 65.0});
    // The ISCWSA frame is the paper's turned 90 deg about z: x_iscwsa = -y_paper, y_iscwsa = x_paper.
    const Eigen::Vector3d g_iscwsa(-paper.g.y(), paper.g.x(), paper.g.z());
    const Eigen::Vector3d h_iscwsa(-paper.h.y(), paper.h.x(), paper.h.z());
    // ISCWSA's own gravity toolface formula on its own readings.
    const double tf_iscwsa = wrap_360(rad_to_deg(std::atan2(-g_iscwsa.x(), -g_iscwsa.y())));
    EXPECT_NEAR(angle_diff(tf_iscwsa, tf), 0.0, 1e-9);
    const Survey s = compute_survey(iscwsa.apply(g_iscwsa), iscwsa.apply(h_iscwsa));
    EXPECT_NEAR(angle_diff(s.gravity_toolface_deg, tf), 0.0, 1e-9);
    EXPECT_NEAR(s.inclination_deg, 60.0, 1e-9);
    EXPECT_NEAR(angle_diff(s.azimuth_deg, 123.0), 0.0, 1e-9);
  }
}

TEST(SensorCalibration, OffsetThenScaleThenAxes) {
  SensorCalibration c;
  c.accelerometer.offset = {10, 20, 30};
  c.accelerometer.scale = {0.5, 0.25, 2.0};
  c.axes = AxisMap::parse({"-z", "x", "y"});
  const Eigen::Vector3d g = c.gravity({12, 24, 31});  // (2, 4, 1) * scale = (1, 1, 2)
  EXPECT_EQ(g, Eigen::Vector3d(-2, 1, 1));
  EXPECT_EQ(c.field({1, 2, 3}), Eigen::Vector3d(-3, 1, 2));
}

}  // namespace
}  // namespace mwd
