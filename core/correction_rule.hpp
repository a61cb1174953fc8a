// When a correction applies: the one rule for live frames and station
// surveys, and where the two differ.
//
// The inputs are the fit's status, whether the fit was made on top of a
// vector solution, whether a vector solution is in force, the reference mode,
// and which of the two asks. The answer is the model that makes the
// compensated azimuth (core/station_survey.hpp's CorrectionModel) and why.
//
//   fit active at its station   both: the polynomial, on the azimuths it was
//                               fitted to (h - b for a fit made on a vector
//                               solution in force, else the raw ones).
//                               Live frames in vector mode with a vector
//                               solution and a fit made on the raw azimuths
//                               take the vector model instead; a survey keeps
//                               the polynomial.
//   fit stale                   a fit made on the vector solution in force
//                               gives way to the vector model alone (both).
//                               Otherwise a live frame keeps the stale
//                               polynomial (flagged stale; in vector mode with
//                               a vector solution, the vector model), while a
//                               survey drops it: the vector model if there is
//                               one, else the raw azimuth.
//   no fit in force             a survey takes the vector model when there is
//   (no fit, fitting, refused)  one; a live frame only in vector mode.
//                               Otherwise the raw azimuth.
#pragma once

#include <cstdint>

#include "core/fit_status.hpp"
#include "core/reference_azimuth.hpp"
#include "core/station_survey.hpp"

namespace mwd {

enum class CorrectionSite : std::uint8_t {
  live_frame,      // every frame, as it comes (FrameProcessor::process)
  station_survey,  // a station survey, averaged (FrameProcessor::last_station_survey)
};
const char* to_string(CorrectionSite s) noexcept;

struct CorrectionInputs {
  FitStatus fit = FitStatus::no_fit;
  bool fit_on_vector = false;    // the fit in force was made on h - b (ActiveFit::vector_id != 0)
  bool vector_in_force = false;  // a vector solution is in force (VectorSolution::valid)
  ReferenceMode mode = ReferenceMode::fixed;
  CorrectionSite site = CorrectionSite::live_frame;
};

enum class CorrectionReason : std::uint8_t {
  no_correction,                 // no fit in force and no vector model to use
  fit_at_station,                // the polynomial at its station, on the raw azimuths
  fit_on_vector_at_station,      // the polynomial at its station, on top of the vector model it was made with
  fit_basis_not_in_force,        // made on a vector solution that is not in force: applied to the raw azimuths
  vector_mode_over_raw_fit,      // live, vector mode: the vector model instead of a polynomial fitted to raw azimuths
  vector_mode_without_fit,       // live, vector mode: the vector model, no fit in force
  stale_fit_on_vector,           // stale, made on the vector model: the vector model alone
  stale_fit_kept,                // live: the stale polynomial stays applied (flagged stale)
  stale_fit_dropped_for_vector,  // survey: the stale polynomial is not applied; the vector model is
  stale_fit_dropped,             // survey: the stale polynomial is not applied, and there is no vector model
  vector_without_fit,            // survey: no fit in force, the vector model
  vector_not_applied,            // live, not vector mode: no fit in force; the vector model is shown, not applied
};
const char* to_string(CorrectionReason r) noexcept;

struct CorrectionChoice {
  CorrectionModel model = CorrectionModel::none;
  CorrectionReason reason = CorrectionReason::no_correction;
};

// The rule. No allocation, no exceptions.
CorrectionChoice choose_correction(const CorrectionInputs& in) noexcept;

// The azimuths the fit in force applies to, and that its station check
// watches: those of h - b when it was made on the vector solution in force.
constexpr bool fit_applies_on_vector(const CorrectionInputs& in) noexcept {
  return has_fit(in.fit) && in.fit_on_vector && in.vector_in_force;
}

}  // namespace mwd
