// Sensor-to-tool calibration: per-axis offset and scale, then an axis map.
//
// A reading in sensor axis k becomes (raw_k - offset_k) * scale_k, and the
// axis map then says which sensor axis, with which sign, is each tool axis.
// The map is written as three strings for tool x, y and z, e.g.
// ["+y", "-x", "+z"]: tool x = +sensor y, tool y = -sensor x, tool z = +sensor z.
// That is exactly the map for a tool built in the ISCWSA frame (x lateral
// left, y high side) to the paper's frame used here (x high side, y right).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

namespace mwd {

class AxisMap {
 public:
  AxisMap() = default;  // identity

  // Parses three entries such as "+y", "-x", "z". Throws std::invalid_argument
  // naming the entry when a sensor axis is unknown or used twice.
  static AxisMap parse(const std::array<std::string_view, 3>& spec);

  Eigen::Vector3d apply(const Eigen::Vector3d& sensor) const noexcept {
    return {sign_[0] * sensor[source_[0]], sign_[1] * sensor[source_[1]], sign_[2] * sensor[source_[2]]};
  }
  std::string to_string() const;  // e.g. "[+y, -x, +z]"

 private:
  std::array<int, 3> source_{0, 1, 2};
  std::array<double, 3> sign_{1.0, 1.0, 1.0};
};

// Offset (in raw counts) and scale (units per count) for one three-axis sensor.
struct AxisCalibration {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();

  Eigen::Vector3d apply(const Eigen::Vector3d& raw) const noexcept { return (raw - offset).cwiseProduct(scale); }
};

struct SensorCalibration {
  AxisCalibration accelerometer;  // counts -> g
  AxisCalibration magnetometer;   // counts -> nT
  AxisMap axes;                   // sensor axes -> tool axes, same for both sensors

  Eigen::Vector3d gravity(const Eigen::Vector3d& raw) const noexcept { return axes.apply(accelerometer.apply(raw)); }
  Eigen::Vector3d field(const Eigen::Vector3d& raw) const noexcept { return axes.apply(magnetometer.apply(raw)); }
};

}  // namespace mwd
