// Fits the error polynomial to a completed sweep's sector means, one point
// per sector, so every sector weighs the same however long the tool lingered.
#pragma once

#include "core/reference_azimuth.hpp"
#include "core/sweep_collector.hpp"
#include "core/trig_polynomial.hpp"

namespace mwd {

struct SweepFit {
  TrigFit fit;
  SweepReference reference;
  double before_max_abs_deg = 0.0;  // |delta| over the sector means, before correction
  double before_rms_deg = 0.0;
  double station_inclination_deg = 0.0;
  double station_azimuth_deg = 0.0;  // compensated azimuth of the station
};

// No allocation.
SweepFit fit_sweep(const Sweep& sweep, const SweepReference& reference, int order,
                   const TrigFitLimits& limits) noexcept;

}  // namespace mwd
