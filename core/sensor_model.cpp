#include "core/sensor_model.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/angles.hpp"

namespace mwd {

Eigen::Matrix3d tool_to_ned(const Attitude& a) noexcept {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(deg_to_rad(a.azimuth_deg), Vector3d::UnitZ()) *
          AngleAxisd(deg_to_rad(a.inclination_deg), Vector3d::UnitY()) *
          AngleAxisd(deg_to_rad(a.toolface_deg), Vector3d::UnitZ()))
      .toRotationMatrix();
}

SensorReadings ideal_readings(const Attitude& attitude, const EarthField& field,
                              const MagneticInterference& interference, double gravity) noexcept {
  const Eigen::Matrix3d ned_to_tool = tool_to_ned(attitude).transpose();
  const double dip = deg_to_rad(field.dip_deg);
  const Eigen::Vector3d b_ned(field.total * std::cos(dip), 0.0, field.total * std::sin(dip));
  SensorReadings r;
  r.g = ned_to_tool * Eigen::Vector3d(0.0, 0.0, gravity);
  r.h = interference.soft_iron * (ned_to_tool * b_ned) + interference.bias;
  return r;
}

}  // namespace mwd
