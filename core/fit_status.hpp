// The life of the polynomial fit, as one status and one function that moves
// it. A status changes only in FitLifecycle::set_status(), and only along the
// transitions fit_transition_allowed() lists (after the pattern of ArduPilot's
// CompassCalibrator::set_status()).
//
//   no_fit   -> fitting   the open sweep fills its first sector
//   fitting  -> no_fit    that sweep restarted with no sector filled
//   any      -> active    a fit installed or restored; stale -> active also
//                         when the tool is back at the fit's station
//   active   -> stale     the tool left the fit's station
//   any      -> refused   a sweep's fit refused with no fit in force, or
//                         with the fit in force, which it drops (its vector
//                         basis is outdated)
//   any      -> no_fit    the fit cleared
//
// A refused sweep with a fit in force that stays in force is no transition:
// the status stays active (or stale) and only the refusal is counted.
#pragma once

#include <cstdint>

namespace mwd {

enum class FitStatus : std::uint8_t {
  no_fit,   // no fit in force, no sweep under way
  fitting,  // no fit in force; the open sweep has at least one sector filled
  active,   // a fit is in force and the tool is at its station
  stale,    // a fit is in force but the tool has left its station
  refused,  // no fit in force: the last completed sweep's fit was refused
};
const char* to_string(FitStatus s) noexcept;

// A fit is in force (STATUS has_fit; the PLC's fit_valid or fit_stale bit).
constexpr bool has_fit(FitStatus s) noexcept { return s == FitStatus::active || s == FitStatus::stale; }

// Whether the lifecycle has a transition from one status to another. Staying
// in the same status is always allowed (and is no transition).
bool fit_transition_allowed(FitStatus from, FitStatus to) noexcept;

class FitLifecycle {
 public:
  FitStatus status() const noexcept { return status_; }

  // The one place the status changes. A transition the lifecycle does not
  // have (no_fit -> stale, for example) changes nothing and returns false.
  bool set_status(FitStatus next) noexcept;

  // Times the tool has left a fit's station (active -> stale).
  std::uint64_t stale_transitions() const noexcept { return stale_transitions_; }

 private:
  FitStatus status_ = FitStatus::no_fit;
  std::uint64_t stale_transitions_ = 0;
};

}  // namespace mwd
