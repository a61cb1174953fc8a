#include "core/sweep_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/angles.hpp"

namespace mwd {

SweepFit fit_sweep(const Sweep& sweep, const SweepReference& reference, int order,
                   const TrigFitLimits& limits) noexcept {
  SweepFit out;
  out.reference = reference;
  out.station_inclination_deg = sweep.inclination_deg;
  std::array<double, kMaxSectors> angle{}, delta{};
  const auto n = static_cast<std::size_t>(sweep.sectors);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    angle[i] = sweep.sector[i].toolface_deg;
    delta[i] = angle_diff(reference.azimuth_deg, sweep.sector[i].azimuth_raw_deg);
    out.before_max_abs_deg = std::max(out.before_max_abs_deg, std::abs(delta[i]));
    sum_sq += delta[i] * delta[i];
  }
  out.before_rms_deg = n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
  // Sector means are at most kMaxSectors <= kSmallFitRows rows: the stack path.
  out.fit = fit_trig_polynomial({angle.data(), n}, {delta.data(), n}, order, limits);
  if (out.fit.ok()) {
    CircularMean az;
    for (std::size_t i = 0; i < n; ++i)
      az.add(sweep.sector[i].azimuth_raw_deg + out.fit.polynomial.evaluate_deg(angle[i]));
    out.station_azimuth_deg = az.mean_deg();
  }
  return out;
}

}  // namespace mwd
