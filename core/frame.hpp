// A six-axis sample as it leaves a tool link, and the same sample in the tool frame.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/calibration_qc.hpp"

namespace mwd {

// The tool frame is the paper's: x points to the high side at toolface 0,
// y to the right of it, z down the tool axis (downhole). g is the gravity
// (down) direction as the accelerometers see it, h the magnetic field.
struct Frame {
  std::int64_t mono_ns = 0;                     // CLOCK_MONOTONIC receive time
  std::int64_t utc_ns = 0;                      // CLOCK_REALTIME receive time (Unix epoch)
  std::uint64_t seq = 0;                        // sequence number assigned by the link
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // accelerometers, calibrated units (g or counts)
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  // fluxgates, calibrated units (nT or counts)
  CalibrationQc calibration;                    // what the calibration said of this sample
};

}  // namespace mwd
