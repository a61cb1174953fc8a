#include "core/correction_rule.hpp"

namespace mwd {

const char* to_string(CorrectionSite s) noexcept {
  switch (s) {
    case CorrectionSite::live_frame: return "live frame";
    case CorrectionSite::station_survey: return "station survey";
  }
  return "unknown";
}

const char* to_string(CorrectionReason r) noexcept {
  switch (r) {
    case CorrectionReason::no_correction: return "no fit and no vector model";
    case CorrectionReason::fit_at_station: return "fit at its station";
    case CorrectionReason::fit_on_vector_at_station: return "fit at its station, on the vector model";
    case CorrectionReason::fit_basis_not_in_force: return "fit made on a vector solution not in force";
    case CorrectionReason::vector_mode_over_raw_fit: return "vector mode: the vector model over a raw-azimuth fit";
    case CorrectionReason::vector_mode_without_fit: return "vector mode: the vector model, no fit";
    case CorrectionReason::stale_fit_on_vector: return "stale fit: the vector model alone";
    case CorrectionReason::stale_fit_kept: return "stale fit kept";
    case CorrectionReason::stale_fit_dropped_for_vector: return "stale fit dropped: the vector model";
    case CorrectionReason::stale_fit_dropped: return "stale fit dropped: no vector model";
    case CorrectionReason::vector_without_fit: return "no fit: the vector model";
    case CorrectionReason::vector_not_applied: return "no fit: the vector model is not applied outside vector mode";
  }
  return "unknown";
}

CorrectionChoice choose_correction(const CorrectionInputs& in) noexcept {
  using M = CorrectionModel;
  using R = CorrectionReason;
  const bool live = in.site == CorrectionSite::live_frame;
  // Live frames in vector mode let the vector model stand over a polynomial
  // that was not made on it; surveys do not look at the mode.
  const bool live_vector_mode = live && in.mode == ReferenceMode::vector && in.vector_in_force;

  switch (in.fit) {
    case FitStatus::active:
      if (fit_applies_on_vector(in)) return {M::vector_polynomial, R::fit_on_vector_at_station};
      if (live_vector_mode) return {M::vector, R::vector_mode_over_raw_fit};
      return {M::polynomial, in.fit_on_vector ? R::fit_basis_not_in_force : R::fit_at_station};

    case FitStatus::stale:
      if (fit_applies_on_vector(in)) return {M::vector, R::stale_fit_on_vector};
      if (live) {
        if (live_vector_mode) return {M::vector, R::vector_mode_over_raw_fit};
        return {M::polynomial, R::stale_fit_kept};
      }
      if (in.vector_in_force) return {M::vector, R::stale_fit_dropped_for_vector};
      return {M::none, R::stale_fit_dropped};

    case FitStatus::no_fit:
    case FitStatus::fitting:
    case FitStatus::refused: break;
  }
  if (!in.vector_in_force) return {M::none, R::no_correction};
  if (!live) return {M::vector, R::vector_without_fit};
  if (live_vector_mode) return {M::vector, R::vector_mode_without_fit};
  return {M::none, R::vector_not_applied};
}

}  // namespace mwd
