// Where a sweep's reference azimuth comes from (the alpha of delta = alpha - alpha').
//
//   fixed       a known azimuth, as on the paper's test stand or from a
//               gyro survey: given in the configuration or by a calibrate
//               command. It belongs to the station where it was given and
//               lapses when that station goes stale, so it can never force a
//               later station's azimuth to an old value.
//   sweep_mean  the circular mean of the sweep's raw azimuths. It removes the
//               toolface-dependent part of the error but cannot see the
//               constant part: the polynomial has nothing to measure it against.
//   vector      the station azimuth the vector interference model estimates
//               against the reference field (core/vector_tracker.hpp). The
//               polynomial is then fitted to the vector-corrected azimuths
//               and removes what the vector model leaves at that station.
//               Without a usable vector solution it falls back to the sweep
//               mean, and says why. A given azimuth still takes precedence.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "core/sweep_collector.hpp"

namespace mwd {

enum class ReferenceMode : std::uint8_t { fixed, sweep_mean, vector };
const char* to_string(ReferenceMode m) noexcept;
std::optional<ReferenceMode> parse_reference_mode(std::string_view s) noexcept;

// What one sweep is fitted against.
struct SweepReference {
  double azimuth_deg = 0.0;
  ReferenceMode mode = ReferenceMode::sweep_mean;  // the mode actually used
  bool given = false;                              // true when a known azimuth was used
  // Why a configured fixed reference was not used, or nullptr.
  const char* fallback_reason = nullptr;
};

class ReferenceAzimuth {
 public:
  explicit ReferenceAzimuth(ReferenceMode mode) noexcept : mode_(mode) {}

  // A known azimuth for the next sweep. inclination_deg is where the tool is
  // now (NaN when unknown): a sweep completed at a different inclination
  // (beyond tolerance_deg) is another station and does not get it.
  void give(double azimuth_deg, double inclination_deg, double tolerance_deg) noexcept;

  // The reference for a completed sweep. vector_azimuth_deg is the vector
  // model's estimate of the station's azimuth (NaN when there is none); it is
  // used in vector mode when no azimuth was given. vector_unusable_reason says
  // why there is none (for the fallback reason).
  SweepReference for_sweep(const Sweep& sweep, double vector_azimuth_deg = std::numeric_limits<double>::quiet_NaN(),
                           const char* vector_unusable_reason = nullptr) noexcept;

  // The station the given reference belongs to went stale: it lapses.
  void station_left() noexcept;

  ReferenceMode mode() const noexcept { return mode_; }
  bool has_given() const noexcept { return given_.has_value(); }
  std::optional<double> given() const noexcept { return given_; }

 private:
  ReferenceMode mode_;
  std::optional<double> given_;
  double given_inclination_deg_ = 0.0;
  bool inclination_known_ = false;
  double tolerance_deg_ = 0.0;
};

}  // namespace mwd
