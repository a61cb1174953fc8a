// The daemon's side of the vector interference model: it keeps the last few
// accepted sweeps from different stations and solves them jointly, as
// multi-station analysis does, so that a station in the short-collar no-go
// zone (horizontal east-west, or near vertical) is carried by the others.
// A solution whose sigmas exceed the limits is reported and not used: the
// previous usable bias, if any, stays in force.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/config_problem.hpp"
#include "core/sensor_model.hpp"
#include "core/vector_model.hpp"

namespace mwd {

struct VectorTrackerConfig {
  int max_stations = 3;                       // sweeps from different stations solved jointly
  double same_station_inclination_deg = 2.0;  // a sweep this close to a kept one replaces it
  double same_station_azimuth_deg = 5.0;
  int frames_per_sector = 32;  // frames kept per toolface sector for the solve
  VectorModelLimits limits;

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting
};

enum class VectorEvent : std::uint8_t {
  none,
  installed,  // a usable joint solution is now in force
  weak,       // solved, but a sigma exceeds its limit: not used
  failed,     // the solver refused the data (see the fit's status)
};
const char* to_string(VectorEvent e) noexcept;

// The bias in force and what it came from.
struct VectorSolution {
  bool valid = false;
  std::uint64_t id = 0;  // increments with every installed solution; 0 = none
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_sigma = Eigen::Vector3d::Zero();
  int stations = 0;
  double residual_rms = 0.0;
  std::int64_t utc_ns = 0;
};

class VectorTracker {
 public:
  VectorTracker(const VectorTrackerConfig& config, const EarthField& reference);  // validates

  // A completed sweep at a station. Allocates (once per sweep, never per frame).
  // Returns what became of the joint solve; last_fit() holds its details.
  VectorEvent add_sweep(VectorSweep sweep, double inclination_deg, double raw_azimuth_deg, std::int64_t utc_ns);

  // A solution restored from the state directory.
  void restore(const VectorSolution& s) noexcept;

  const VectorSolution& solution() const noexcept { return solution_; }
  const VectorFit& last_fit() const noexcept { return last_fit_; }
  // The last sweep's station azimuth from the last solve (NaN when not usable).
  double last_station_azimuth_deg() const noexcept { return last_station_azimuth_deg_; }
  double last_station_azimuth_sigma_deg() const noexcept { return last_station_azimuth_sigma_deg_; }
  // Why the last solve was not used ("" when it was); lives until the next add_sweep.
  const std::string& last_reason() const noexcept { return last_reason_; }
  std::size_t stations_kept() const noexcept { return kept_.size(); }
  const EarthField& reference() const noexcept { return reference_; }
  const VectorTrackerConfig& config() const noexcept { return config_; }

 private:
  struct KeptSweep {
    VectorSweep sweep;
    double inclination_deg;
    double raw_azimuth_deg;
  };

  VectorTrackerConfig config_;
  EarthField reference_;
  std::deque<KeptSweep> kept_;
  VectorSolution solution_;
  VectorFit last_fit_;
  double last_station_azimuth_deg_;
  double last_station_azimuth_sigma_deg_;
  std::string last_reason_;
  std::uint64_t next_id_ = 1;
};

}  // namespace mwd
