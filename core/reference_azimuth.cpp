#include "core/reference_azimuth.hpp"

#include <cmath>

#include "core/angles.hpp"

namespace mwd {

const char* to_string(ReferenceMode m) noexcept {
  switch (m) {
    case ReferenceMode::fixed: return "fixed";
    case ReferenceMode::sweep_mean: return "sweep-mean";
    case ReferenceMode::vector: return "vector";
  }
  return "unknown";
}

std::optional<ReferenceMode> parse_reference_mode(std::string_view s) noexcept {
  if (s == "fixed") return ReferenceMode::fixed;
  if (s == "sweep-mean") return ReferenceMode::sweep_mean;
  if (s == "vector") return ReferenceMode::vector;
  return std::nullopt;
}

void ReferenceAzimuth::give(double azimuth_deg, double inclination_deg, double tolerance_deg) noexcept {
  given_ = wrap_360(azimuth_deg);
  inclination_known_ = std::isfinite(inclination_deg);
  given_inclination_deg_ = inclination_deg;
  tolerance_deg_ = tolerance_deg;
}

void ReferenceAzimuth::station_left() noexcept { given_.reset(); }

SweepReference ReferenceAzimuth::for_sweep(const Sweep& sweep, double vector_azimuth_deg,
                                           const char* vector_unusable_reason) noexcept {
  SweepReference r;
  r.azimuth_deg = sweep.azimuth_raw_mean_deg;
  r.mode = ReferenceMode::sweep_mean;
  if (given_ && inclination_known_ && std::abs(sweep.inclination_deg - given_inclination_deg_) > tolerance_deg_) {
    // The tool moved between the calibrate command and the end of the sweep.
    given_.reset();
    r.fallback_reason = "reference azimuth was given at another inclination; it lapsed";
  }
  if (given_) {
    r.azimuth_deg = *given_;
    r.mode = ReferenceMode::fixed;
    r.given = true;
    // Bound to this station from now on; station_left() ends it.
    inclination_known_ = true;
    given_inclination_deg_ = sweep.inclination_deg;
  } else if (mode_ == ReferenceMode::vector && std::isfinite(vector_azimuth_deg)) {
    r.azimuth_deg = wrap_360(vector_azimuth_deg);
    r.mode = ReferenceMode::vector;
  } else if (mode_ == ReferenceMode::vector && r.fallback_reason == nullptr) {
    r.fallback_reason = vector_unusable_reason != nullptr
                            ? vector_unusable_reason
                            : "no usable vector model for this sweep; fitted against the sweep mean";
  } else if (mode_ == ReferenceMode::fixed && r.fallback_reason == nullptr) {
    r.fallback_reason = "no reference azimuth given for this station; fitted against the sweep mean";
  }
  return r;
}

}  // namespace mwd
