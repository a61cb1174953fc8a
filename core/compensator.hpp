// Applies the active fit, alpha'' = alpha' + delta(phi), and watches whether
// the tool is still at the station the fit was made at. A fit does not carry
// to another station (METHOD.md, "Where the method holds"), so once the tool
// has left, the correction is reported stale.
//
// The station check compares running means over a window of recent frames
// of the inclination and of the *compensated* azimuth (the raw azimuth swings
// with toolface during the very rotation the fit came from) against the
// fit's station, with hysteresis so that the flag does not flap.
//
// The fit's status (core/fit_status.hpp) lives here, with the fit: every
// change of it goes through FitLifecycle::set_status().
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/angles.hpp"
#include "core/config_problem.hpp"
#include "core/fit_status.hpp"
#include "core/reference_azimuth.hpp"
#include "core/survey.hpp"
#include "core/trig_polynomial.hpp"

namespace mwd {

struct StationTolerance {
  double inclination_deg = 2.0;  // leaving by more than this marks the fit stale
  double azimuth_deg = 5.0;
  double hysteresis = 0.5;            // back within this fraction of the tolerances clears it
  std::uint32_t window_frames = 100;  // running-mean window (about one rotation)

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting
};

struct ActiveFit {
  TrigPolynomial polynomial;
  double station_inclination_deg = 0.0;
  double station_azimuth_deg = 0.0;  // compensated magnetic azimuth of the station
  ReferenceMode reference_mode = ReferenceMode::sweep_mean;
  double reference_azimuth_deg = 0.0;
  bool reference_given = false;
  std::int64_t utc_ns = 0;  // when the fit was made
  std::uint64_t id = 0;     // increments with every installed fit
  double residual_before_rms_deg = 0.0;
  double residual_before_max_deg = 0.0;
  double residual_after_rms_deg = 0.0;
  double residual_after_max_deg = 0.0;
  std::uint64_t samples = 0;
  // The vector solution the polynomial was fitted on top of (its azimuths
  // were those of h - b); 0 when it was fitted to the raw azimuths.
  std::uint64_t vector_id = 0;
};

struct Correction {
  bool has_fit = false;
  bool stale = false;        // tool has left the fit's station
  double delta_deg = 0.0;    // delta(phi) applied (0 without a fit)
  double azimuth_deg = 0.0;  // compensated magnetic azimuth, [0, 360)
};

enum class InstallResult : std::uint8_t {
  installed,
  // A sweep-mean fit must not replace a fit made against a given reference at
  // the same station: it would bring the constant error back.
  refused_would_replace_given_reference,
  // A saved fit made on top of a vector solution that is not in force.
  refused_vector_basis,
};
const char* to_string(InstallResult r) noexcept;

class Compensator {
 public:
  explicit Compensator(const StationTolerance& tolerance);  // allocates the window once

  InstallResult install(const ActiveFit& fit) noexcept;
  void clear() noexcept;
  // The sweep that will make the next fit: with no fit in force the status
  // follows it (fitting while it has a sector filled, else no fit).
  void sweep_progress(int sectors_filled) noexcept;
  // A sweep's fit was refused. Without a fit in force, or with drop_fit (the
  // fit in force is outdated), the status becomes refused and the fit goes;
  // otherwise the fit in force stays.
  void refuse(bool drop_fit) noexcept;

  // Per frame: no allocation.
  Correction correct(const Survey& survey) noexcept;

  FitStatus status() const noexcept { return lifecycle_.status(); }
  bool has_fit() const noexcept { return mwd::has_fit(status()); }
  bool stale() const noexcept { return status() == FitStatus::stale; }
  const ActiveFit& fit() const noexcept { return fit_; }
  std::uint64_t stale_transitions() const noexcept { return lifecycle_.stale_transitions(); }
  // Running means the station check is using (for display and tests).
  double window_inclination_deg() const noexcept;
  double window_azimuth_deg() const noexcept { return az_.mean_deg(); }

 private:
  struct Sample {
    double inclination = 0.0;
    double az_cos = 0.0, az_sin = 0.0;
    bool has_azimuth = false;
  };
  void push(const Survey& s, double azimuth_deg) noexcept;
  void update_stale() noexcept;
  void reset_window() noexcept;

  StationTolerance tol_;
  ActiveFit fit_{};
  FitLifecycle lifecycle_;

  std::vector<Sample> window_;
  std::size_t head_ = 0, filled_ = 0;
  double inc_sum_ = 0.0;
  CircularMean az_;
};

}  // namespace mwd
