#include "core/vector_tracker.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/angles.hpp"

namespace mwd {

std::optional<ConfigProblem> VectorTrackerConfig::check() const noexcept {
  if (auto p = check_range(Setting::vector_max_stations, max_stations, 1.0, 20.0, Ends::closed)) return p;
  if (auto p = check_range(Setting::vector_same_station_inclination_deg, same_station_inclination_deg, 0.0, 20.0,
                           Ends::open_low))
    return p;
  if (auto p =
          check_range(Setting::vector_same_station_azimuth_deg, same_station_azimuth_deg, 0.0, 90.0, Ends::open_low))
    return p;
  if (auto p = check_range(Setting::vector_frames_per_sector, frames_per_sector, 1.0, 4096.0, Ends::closed)) return p;
  if (auto p = check_positive_number(Setting::vector_max_bias_sigma_nt, limits.max_bias_sigma_nt)) return p;
  return check_positive_number(Setting::vector_max_azimuth_sigma_deg, limits.max_azimuth_sigma_deg);
}

void VectorTrackerConfig::validate() const { throw_if(check()); }

const char* to_string(VectorEvent e) noexcept {
  switch (e) {
    case VectorEvent::none: return "none";
    case VectorEvent::installed: return "installed";
    case VectorEvent::weak: return "weak";
    case VectorEvent::failed: return "failed";
  }
  return "unknown";
}

namespace {
const VectorTrackerConfig& validated(const VectorTrackerConfig& c, const EarthField& r) {
  c.validate();
  if (!std::isfinite(r.total) || !(r.total > 0.0) || !std::isfinite(r.dip_deg) || std::abs(r.dip_deg) >= 90.0)
    throw std::invalid_argument("the reference field needs a positive total and a dip in (-90, 90)");
  return c;
}
}  // namespace

VectorTracker::VectorTracker(const VectorTrackerConfig& config, const EarthField& reference)
    : config_(validated(config, reference)),
      reference_(reference),
      last_station_azimuth_deg_(std::numeric_limits<double>::quiet_NaN()),
      last_station_azimuth_sigma_deg_(std::numeric_limits<double>::quiet_NaN()) {}

void VectorTracker::restore(const VectorSolution& s) noexcept {
  if (!s.valid) return;
  solution_ = s;
  if (s.id >= next_id_) next_id_ = s.id + 1;
}

VectorEvent VectorTracker::add_sweep(VectorSweep sweep, double inclination_deg, double raw_azimuth_deg,
                                     std::int64_t utc_ns) {
  last_station_azimuth_deg_ = std::numeric_limits<double>::quiet_NaN();
  last_station_azimuth_sigma_deg_ = std::numeric_limits<double>::quiet_NaN();
  last_reason_.clear();

  // A sweep at a station already kept replaces it (the newer sweep is the
  // better picture of the tool as it is now); otherwise the oldest goes.
  for (auto it = kept_.begin(); it != kept_.end(); ++it) {
    if (std::abs(it->inclination_deg - inclination_deg) <= config_.same_station_inclination_deg &&
        std::abs(angle_diff(it->raw_azimuth_deg, raw_azimuth_deg)) <= config_.same_station_azimuth_deg) {
      kept_.erase(it);
      break;
    }
  }
  kept_.push_back(KeptSweep{std::move(sweep), inclination_deg, raw_azimuth_deg});
  while (kept_.size() > static_cast<std::size_t>(config_.max_stations)) kept_.pop_front();

  std::vector<VectorSweep> sweeps;
  sweeps.reserve(kept_.size());
  for (const KeptSweep& k : kept_) sweeps.push_back(k.sweep);
  last_fit_ = fit_vector_model(sweeps, reference_, config_.limits);

  if (!last_fit_.ok()) {
    last_reason_ = std::string("vector model not solved: ") + to_string(last_fit_.status);
    // A sweep the solver refuses must not poison later joint solves.
    kept_.pop_back();
    return VectorEvent::failed;
  }
  const VectorStationResult& newest = last_fit_.stations.back();
  if (last_fit_.weak) {
    last_reason_ = "vector model weak: " + last_fit_.reason;
    return VectorEvent::weak;
  }
  last_station_azimuth_deg_ = newest.azimuth_deg;
  last_station_azimuth_sigma_deg_ = newest.azimuth_sigma_deg;
  solution_.valid = true;
  solution_.id = next_id_++;
  solution_.bias = last_fit_.bias;
  solution_.bias_sigma = last_fit_.bias_sigma;
  solution_.stations = static_cast<int>(kept_.size());
  solution_.residual_rms = last_fit_.residual_rms;
  solution_.utc_ns = utc_ns;
  return VectorEvent::installed;
}

}  // namespace mwd
