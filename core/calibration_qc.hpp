// What the calibration in force says about one sample: the temperature its
// coefficients were taken at, and whether that is inside the calibrated range
// and the sample inside the calibration's validity (core/tool_calibration.hpp).
#pragma once

#include <cstddef>

namespace mwd {

// The longest calibration id (a file's id is checked against it), so that a
// station survey can carry the id in a fixed buffer.
inline constexpr std::size_t kMaxCalibrationIdLength = 63;

struct CalibrationQc {
  bool temperature_known = false;  // the link gave the tool's temperature
  // The temperature the coefficients were taken at: the tool's, or the
  // calibration's reference temperature when the link carries none.
  double temperature_c = 25.0;
  bool out_of_range = false;  // the tool's temperature is outside the calibrated range
  bool expired = false;       // the sample is later than the calibration's valid-until day
  bool flagged() const noexcept { return out_of_range || expired; }
};

}  // namespace mwd
