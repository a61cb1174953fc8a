// A small rotation, Rz·Ry·Rx by angles in degrees: a sensor block's
// misalignment in the tool, for tests with known truth.
#pragma once

#include <Eigen/Geometry>

#include "core/angles.hpp"

namespace mwd {

inline Eigen::Matrix3d small_rotation(double x_deg, double y_deg, double z_deg) {
  return (Eigen::AngleAxisd(deg_to_rad(z_deg), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg_to_rad(y_deg), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg_to_rad(x_deg), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace mwd
