// The forward model that is the tests' source of known truth (METHOD.md
// item 6): the tool-to-NED rotation Rz(A) Ry(I) Rz(phi), and what ideal
// sensors read with it. If it broke, every test built on it would measure
// against a wrong truth, so it is checked against first principles here.
#include "core/sensor_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "core/angles.hpp"
#include "core/survey.hpp"

namespace mwd {
namespace {

TEST(SensorModel, TheRotationIsProperAndOrthonormal) {
  for (double inc : {0.0, 17.0, 90.0, 163.0})
    for (double az : {0.0, 45.0, 271.0})
      for (double tf : {0.0, 120.0, 359.0}) {
        const Eigen::Matrix3d r = tool_to_ned({inc, az, tf});
        EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
      }
}

TEST(SensorModel, TheToolAxisPointsAlongInclinationAndAzimuth) {
  // The tool's z axis in NED: (sin I cos A, sin I sin A, cos I), whatever the toolface.
  for (double tf : {0.0, 77.0, 200.0}) {
    const Eigen::Vector3d axis = tool_to_ned({30.0, 60.0, tf}) * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(axis.x(), std::sin(deg_to_rad(30.0)) * std::cos(deg_to_rad(60.0)), 1e-12);
    EXPECT_NEAR(axis.y(), std::sin(deg_to_rad(30.0)) * std::sin(deg_to_rad(60.0)), 1e-12);
    EXPECT_NEAR(axis.z(), std::cos(deg_to_rad(30.0)), 1e-12);
  }
  EXPECT_TRUE(tool_to_ned({0.0, 0.0, 0.0}).isApprox(Eigen::Matrix3d::Identity()));
}

TEST(SensorModel, IdealReadingsHaveTheFieldsMagnitudesAndDip) {
  const EarthField field{48500.0, 67.5};
  for (double inc : {5.0, 45.0, 90.0, 120.0})
    for (double az : {10.0, 190.0})
      for (double tf : {0.0, 250.0}) {
        const SensorReadings r = ideal_readings({inc, az, tf}, field, {}, 0.98);
        EXPECT_NEAR(r.g.norm(), 0.98, 1e-12);
        EXPECT_NEAR(r.h.norm(), field.total, 1e-8);
        const double dip = rad_to_deg(std::asin(r.g.dot(r.h) / (r.g.norm() * r.h.norm())));
        EXPECT_NEAR(dip, field.dip_deg, 1e-9);
      }
}

// With this model the survey formulas return the attitude exactly.
TEST(SensorModel, TheSurveyOfIdealReadingsIsTheAttitude) {
  for (double inc : {10.0, 45.0, 90.0, 150.0})
    for (double az : {0.5, 95.0, 181.0, 359.0})
      for (double tf : {0.0, 33.0, 180.0, 301.0}) {
        const SensorReadings r = ideal_readings({inc, az, tf}, {50000.0, 60.0});
        const Survey s = compute_survey(r.g, r.h);
        ASSERT_TRUE(s.ok());
        EXPECT_NEAR(s.inclination_deg, inc, 1e-9);
        EXPECT_NEAR(angle_diff(s.azimuth_deg, az), 0.0, 1e-9) << inc << " " << az << " " << tf;
        EXPECT_NEAR(angle_diff(s.gravity_toolface_deg, tf), 0.0, 1e-9) << inc << " " << az << " " << tf;
      }
}

TEST(SensorModel, InterferenceIsFixedInTheToolFrame) {
  const EarthField field{50000.0, 60.0};
  MagneticInterference m;
  m.bias = Eigen::Vector3d(100.0, -200.0, 300.0);
  m.soft_iron = Eigen::Vector3d(1.02, 0.99, 1.0).asDiagonal();
  for (double tf : {0.0, 90.0, 180.0}) {
    const Attitude a{60.0, 75.0, tf};
    const SensorReadings clean = ideal_readings(a, field);
    const SensorReadings bent = ideal_readings(a, field, m);
    EXPECT_EQ(bent.g, clean.g) << "the accelerometers do not see the magnet";
    EXPECT_LT((bent.h - (m.soft_iron * clean.h + m.bias)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

}  // namespace
}  // namespace mwd
