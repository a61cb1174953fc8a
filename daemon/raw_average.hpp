// The raw counts of a still tool averaged over a set time, for a calibration
// stand (`mwdctl stand-capture`, docs/calibration.md): the display command
// {"cmd":"average","seconds":S} starts one, and the processing thread feeds it
// every frame until S seconds of samples are in, then sends one AVERAGE line.
// The counts are the link's, before calibration, in the sensor axes: what a
// stand fit needs. No allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/tool_link.hpp"

namespace mwd::daemon {

struct RawAverage {
  std::uint64_t request_id = 0;  // the command's id, so that a client knows its own average
  std::uint64_t frames = 0;
  double seconds = 0.0;                  // from the first frame's sample time to the last's
  std::array<double, 3> g{}, h{};        // mean counts
  std::array<double, 3> g_sd{}, h_sd{};  // standard deviation of the counts (the tool moving shows here)
  std::uint64_t temperature_frames = 0;  // frames that carried a temperature
  double temperature_c = 0.0;            // their mean (meaningful when temperature_frames > 0)
  std::uint64_t saturated_frames = 0;    // frames whose status said a value was clipped
  std::int64_t last_utc_ns = 0;
};

class RawAverager {
 public:
  // Starts a new average of `seconds` (any running one is abandoned).
  void start(double seconds, std::uint64_t request_id = 0) noexcept;
  bool active() const noexcept { return active_; }
  // Adds a frame; true when it completed the average (result() then holds it
  // and the averager is idle again). A frame the survey rejected (usable
  // false: NaN or zero vectors) only moves the time on.
  bool add(const drivers::RawFrame& f, bool usable = true) noexcept;
  const RawAverage& result() const noexcept { return result_; }

 private:
  bool active_ = false;
  double seconds_ = 0.0;
  std::uint64_t request_id_ = 0;
  std::int64_t first_mono_ns_ = 0;
  std::uint64_t n_ = 0, nt_ = 0, saturated_ = 0;
  std::array<double, 6> sum_{}, sum_sq_{};
  double temp_sum_ = 0.0;
  RawAverage result_{};
  bool started_ = false;

  bool finish_if_due(const drivers::RawFrame& f) noexcept;
};

// {"class":"AVERAGE","id":..,"time":..,"frames":..,"seconds":..,"g":[..],"h":[..],
//  "g_sd":[..],"h_sd":[..],"temp_c":..|null,"saturated_frames":..}
std::size_t format_average(const RawAverage& a, char* buf, std::size_t cap) noexcept;

}  // namespace mwd::daemon
