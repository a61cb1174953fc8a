#include "core/fit_status.hpp"

namespace mwd {

const char* to_string(FitStatus s) noexcept {
  switch (s) {
    case FitStatus::no_fit: return "no fit";
    case FitStatus::fitting: return "fitting";
    case FitStatus::active: return "active";
    case FitStatus::stale: return "stale";
    case FitStatus::refused: return "refused";
  }
  return "unknown";
}

bool fit_transition_allowed(FitStatus from, FitStatus to) noexcept {
  if (from == to) return true;
  switch (to) {
    case FitStatus::no_fit: return true;  // the fit cleared, or the sweep that was under way restarted
    case FitStatus::fitting:
      return from == FitStatus::no_fit;  // a fit in force, or a refusal, is not hidden by a new sweep
    case FitStatus::active:
      return true;  // a fit installed (or restored) from any status; stale -> active: back at the station
    case FitStatus::stale: return from == FitStatus::active;  // only a fit in force can go stale
    case FitStatus::refused:
      // A sweep's fit refused with no fit in force (usually from fitting, but a
      // sweep may complete on the frame its first sector fills), or together
      // with the fit in force that it drops.
      return true;
  }
  return false;
}

bool FitLifecycle::set_status(FitStatus next) noexcept {
  if (!fit_transition_allowed(status_, next)) return false;
  if (status_ == FitStatus::active && next == FitStatus::stale) ++stale_transitions_;
  status_ = next;
  return true;
}

}  // namespace mwd
