// Forward model of a six-axis tool: what ideal sensors read at a given
// attitude in a given Earth field, with a tool-fixed magnetic interference.
// The tool-to-NED rotation is Rz(A) * Ry(I) * Rz(phi) (METHOD.md item 6);
// with it compute_survey() returns I, A and phi exactly, so the model is the
// source of known truth for tests, benchmarks and the simulated tool.
#pragma once

#include <Eigen/Core>

namespace mwd {

struct Attitude {
  double inclination_deg = 0.0;
  double azimuth_deg = 0.0;   // magnetic azimuth
  double toolface_deg = 0.0;  // gravity toolface
};

struct EarthField {
  double total = 50000.0;  // |B|, in the magnetometer's units
  double dip_deg = 60.0;   // positive down
};

// Tool-fixed interference: h_measured = soft_iron * h_earth + bias.
struct MagneticInterference {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();           // hard iron, tool frame
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();  // induced, tool frame
};

Eigen::Matrix3d tool_to_ned(const Attitude& attitude) noexcept;

struct SensorReadings {
  Eigen::Vector3d g;  // gravity direction times gravity magnitude, tool frame
  Eigen::Vector3d h;  // magnetic field, tool frame
};

SensorReadings ideal_readings(const Attitude& attitude, const EarthField& field,
                              const MagneticInterference& interference = {}, double gravity = 1.0) noexcept;

}  // namespace mwd
