#include "core/frame_processor.hpp"

#include <cmath>
#include <limits>

#include "core/angles.hpp"
#include "core/correction_rule.hpp"

namespace mwd {

double NorthReference::to_true(double magnetic_deg) const noexcept { return wrap_360(magnetic_deg + declination_deg); }
double NorthReference::to_grid(double magnetic_deg) const noexcept {
  return wrap_360(magnetic_deg + declination_deg - grid_convergence_deg);
}

std::optional<ConfigProblem> ProcessorConfig::check() const noexcept {
  if (auto p = sweep.check()) return p;
  if (auto p = station.check()) return p;
  if (auto p = check_range(Setting::survey_azimuth_min_inclination_deg, survey.azimuth_min_inclination_deg, 0.0, 45.0,
                           Ends::open_high))
    return p;
  if (auto p = check_range(Setting::survey_gravity_toolface_min_inclination_deg,
                           survey.gravity_toolface_min_inclination_deg, 0.0, 45.0, Ends::open_high))
    return p;
  if (auto p = check_at_least(Setting::fit_max_condition, fit_limits.max_condition, 1.0)) return p;
  if (auto p = check_positive(Setting::max_fit_residual_rms_deg, max_fit_residual_rms_deg)) return p;
  if (reference_azimuth_deg)
    if (auto p = check_finite(Setting::reference_azimuth_deg, *reference_azimuth_deg)) return p;
  if (auto p = check_range(Setting::north_declination_deg, north.declination_deg, -180.0, 180.0, Ends::closed))
    return p;
  if (auto p = check_range(Setting::north_grid_convergence_deg, north.grid_convergence_deg, -10.0, 10.0, Ends::closed))
    return p;
  if (auto p = qc.check()) return p;
  if (reference_field) {
    if (auto p = check_positive_number(Setting::reference_field_total, reference_field->total)) return p;
    if (auto p = check_range(Setting::reference_field_dip_deg, reference_field->dip_deg, -90.0, 90.0, Ends::open))
      return p;
    if (vector_enabled)
      if (auto p = vector.check()) return p;
  }
  if (station_surveys)
    if (auto p = still.check()) return p;
  if (auto p = check_range(Setting::max_frame_rate_hz, max_frame_rate_hz, 0.0, 10000.0, Ends::open_low)) return p;
  if (reference_mode == ReferenceMode::vector && !(reference_field && vector_enabled)) {
    ConfigProblem p;
    p.setting = Setting::reference_mode;
    p.bound = reference_field ? Bound::needs_vector_model : Bound::needs_reference_field;
    return p;
  }
  return std::nullopt;
}

void ProcessorConfig::validate() const { throw_if(check()); }

const char* to_string(FitEvent e) noexcept {
  switch (e) {
    case FitEvent::none: return "none";
    case FitEvent::installed: return "installed";
    case FitEvent::refused_fit: return "refused: fit not determined";
    case FitEvent::refused_residual: return "refused: residual above bound";
    case FitEvent::refused_given_reference: return "refused: would replace a fit made with a given reference";
  }
  return "unknown";
}

namespace {
const ProcessorConfig& validated(const ProcessorConfig& c) {
  c.validate();
  return c;
}
}  // namespace

FrameProcessor::FrameProcessor(const ProcessorConfig& config)
    : config_(validated(config)),
      compensator_(config_.station),
      collector_(config_.sweep),
      reference_(config_.reference_mode),
      last_inclination_deg_(std::numeric_limits<double>::quiet_NaN()) {
  if (config_.reference_field && config_.vector_enabled) {
    tracker_.emplace(config_.vector, *config_.reference_field);
    frames_.emplace(config_.sweep.sectors, config_.vector.frames_per_sector);
  }
  if (config_.station_surveys) detector_.emplace(config_.still, config_.max_frame_rate_hz);
  if (config_.reference_azimuth_deg)
    reference_.give(*config_.reference_azimuth_deg, last_inclination_deg_, config_.station.inclination_deg);
}

void FrameProcessor::give_reference(double azimuth_deg) noexcept {
  reference_.give(azimuth_deg, last_inclination_deg_, config_.station.inclination_deg);
}

void FrameProcessor::request_survey(double md_m) noexcept {
  if (detector_) detector_->request_survey(md_m);
}

// The averaged frame goes through the same computation as every frame,
// without touching the running state (station window, sweep): a survey is
// an observation, not a step of the pipeline.
void FrameProcessor::take_station_survey(const AveragedFrame& a, const CalibrationQc& calibration) noexcept {
  StationSurvey& st = station_;
  st = StationSurvey{};
  if (calibration.temperature_known) st.temperature_c = calibration.temperature_c;
  st.calibration_out_of_range = calibration.out_of_range;
  st.calibration_expired = calibration.expired;
  st.utc_ns = a.last_utc_ns;
  st.trigger = a.trigger;
  st.md_m = a.md_m;
  st.frames = a.frames;
  st.g = a.g;
  st.h = a.h;
  const Survey raw = compute_survey(a.g, a.h, config_.survey);
  st.inclination_deg = raw.inclination_deg;
  st.azimuth_defined = raw.ok() && raw.azimuth_defined;
  st.azimuth_raw_deg = raw.azimuth_deg;
  st.toolface_deg = raw.toolface_deg;
  st.toolface_kind = raw.toolface_kind;
  st.total_gravity = raw.total_gravity;
  Survey field = raw;
  const bool has_vector = tracker_ && tracker_->solution().valid;
  if (has_vector) {
    field = compute_survey(a.g, a.h - tracker_->solution().bias, config_.survey);
    st.azimuth_vector_deg = field.azimuth_deg;
  }
  st.total_field = field.total_field;
  st.dip_deg = field.dip_deg;

  // The correction that holds for a survey (core/correction_rule.hpp).
  const CorrectionChoice choice = choose_correction(correction_inputs(has_vector, CorrectionSite::station_survey));
  st.model = choice.model;
  st.azimuth_compensated_deg = raw.azimuth_deg;
  switch (choice.model) {
    case CorrectionModel::none: break;
    case CorrectionModel::vector: st.azimuth_compensated_deg = field.azimuth_deg; break;
    case CorrectionModel::polynomial:
    case CorrectionModel::vector_polynomial: {
      const ActiveFit& fit = compensator_.fit();
      const Survey& basis = choice.model == CorrectionModel::vector_polynomial ? field : raw;
      st.azimuth_compensated_deg = wrap_360(basis.azimuth_deg + fit.polynomial.evaluate_deg(basis.toolface_deg));
      st.fit_id = fit.id;
      break;
    }
  }
  st.azimuth_true_deg = config_.north.to_true(st.azimuth_compensated_deg);
  st.azimuth_grid_deg = config_.north.to_grid(st.azimuth_compensated_deg);
  st.qc = check_survey_qc(raw.total_gravity, field.total_field, field.dip_deg, config_.reference_field, config_.qc);
  ++station_surveys_;
}

CorrectionInputs FrameProcessor::correction_inputs(bool vector_in_force, CorrectionSite site) const noexcept {
  return {compensator_.status(), compensator_.fit().vector_id != 0, vector_in_force, config_.reference_mode, site};
}

void FrameProcessor::restore_vector(const VectorSolution& solution) noexcept {
  if (tracker_) tracker_->restore(solution);
}

InstallResult FrameProcessor::restore(const ActiveFit& fit) noexcept {
  // A polynomial fitted on top of a vector solution is only valid with that
  // solution; without it (model disabled, or not restored) it is dropped.
  if (fit.vector_id != 0 && !(tracker_ && tracker_->solution().valid && tracker_->solution().id == fit.vector_id))
    return InstallResult::refused_vector_basis;
  const InstallResult r = compensator_.install(fit);
  if (r == InstallResult::installed && fit.id >= next_fit_id_) next_fit_id_ = fit.id + 1;
  return r;
}

VectorEvent FrameProcessor::solve_vector(const Frame& frame) noexcept {
  const Sweep& sweep = collector_.sweep();
  try {
    return tracker_->add_sweep(frames_->to_vector_sweep(), sweep.inclination_deg, sweep.azimuth_raw_mean_deg,
                               frame.utc_ns);
  } catch (const std::bad_alloc&) {
    // Once per sweep the solve needs memory; without it the sweep is not solved.
    return VectorEvent::failed;
  }
}

FitEvent FrameProcessor::refit(const Frame& frame, VectorEvent vector_event) noexcept {
  const Sweep& collected = collector_.sweep();
  // In vector mode the polynomial is fitted to the vector-corrected azimuths
  // against the vector model's station azimuth: it removes what the vector
  // model leaves at this station. Without a solution it falls back (and says so).
  const bool vector_mode = config_.reference_mode == ReferenceMode::vector;
  const bool vector_basis = vector_mode && tracker_ && tracker_->solution().valid;
  fitted_sweep_ =
      vector_basis ? frames_->corrected_sweep(collected, tracker_->solution().bias, config_.survey) : collected;
  const Sweep& sweep = fitted_sweep_;
  double vector_azimuth = std::numeric_limits<double>::quiet_NaN();
  const char* why = nullptr;
  if (vector_basis) {
    vector_azimuth =
        vector_event == VectorEvent::installed ? tracker_->last_station_azimuth_deg() : sweep.azimuth_raw_mean_deg;
  } else if (vector_mode && tracker_ && !tracker_->last_reason().empty()) {
    why = tracker_->last_reason().c_str();  // lives until the next sweep
  }
  last_fit_ =
      fit_sweep(sweep, reference_.for_sweep(sweep, vector_azimuth, why), config_.sweep.order, config_.fit_limits);
  const std::uint64_t basis_id = vector_basis ? tracker_->solution().id : 0;
  const FitEvent event = !last_fit_.fit.ok() ? FitEvent::refused_fit
                         : last_fit_.fit.residual_rms > config_.max_fit_residual_rms_deg
                             ? FitEvent::refused_residual
                             : install_fit(frame, sweep, basis_id);
  if (event == FitEvent::installed) {
    ++fits_installed_;
  } else {
    ++fits_refused_;
    // A polynomial made on an older basis is meaningless on top of a new vector solution.
    compensator_.refuse(vector_mode && compensator_.has_fit() && compensator_.fit().vector_id != basis_id);
  }
  return event;
}

FitEvent FrameProcessor::install_fit(const Frame& frame, const Sweep& sweep, std::uint64_t basis_id) noexcept {
  ActiveFit fit;
  fit.polynomial = last_fit_.fit.polynomial;
  fit.station_inclination_deg = last_fit_.station_inclination_deg;
  fit.station_azimuth_deg = last_fit_.station_azimuth_deg;
  fit.reference_mode = last_fit_.reference.mode;
  fit.reference_azimuth_deg = last_fit_.reference.azimuth_deg;
  fit.reference_given = last_fit_.reference.given;
  fit.utc_ns = frame.utc_ns;
  fit.id = next_fit_id_;
  fit.residual_before_max_deg = last_fit_.before_max_abs_deg;
  fit.residual_before_rms_deg = last_fit_.before_rms_deg;
  fit.residual_after_max_deg = last_fit_.fit.residual_max_abs;
  fit.residual_after_rms_deg = last_fit_.fit.residual_rms;
  fit.samples = sweep.samples;
  fit.vector_id = basis_id;
  if (compensator_.install(fit) != InstallResult::installed) return FitEvent::refused_given_reference;
  ++next_fit_id_;
  return FitEvent::installed;
}

ProcessedFrame FrameProcessor::process(const Frame& frame) noexcept {
  ProcessedFrame out;
  out.frame = frame;
  out.survey = compute_survey(frame.g, frame.h, config_.survey);
  if (out.survey.ok()) last_inclination_deg_ = out.survey.inclination_deg;
  if (tracker_ && tracker_->solution().valid) {
    out.has_vector = true;
    out.vector_survey = compute_survey(frame.g, frame.h - tracker_->solution().bias, config_.survey);
  }

  // The polynomial applies to the azimuths it was fitted to (and its station
  // check watches them): the vector-corrected ones when it was made on top of
  // a vector solution, else the raw ones. Then the rule says which correction
  // the frame reports (core/correction_rule.hpp).
  const bool on_vector = fit_applies_on_vector(correction_inputs(out.has_vector, CorrectionSite::live_frame));
  const FitStatus before = compensator_.status();
  out.correction = compensator_.correct(on_vector ? out.vector_survey : out.survey);
  if (before == FitStatus::active && compensator_.status() == FitStatus::stale) reference_.station_left();
  out.model = choose_correction(correction_inputs(out.has_vector, CorrectionSite::live_frame)).model;
  if (out.model == CorrectionModel::vector) {
    out.correction.delta_deg = 0.0;
    out.correction.azimuth_deg = out.vector_survey.azimuth_deg;
  }

  out.sweep_event = collector_.add(out.survey, frame.mono_ns);
  if (frames_) {
    // The frame store mirrors the collector's open sweep.
    if (is_restart(out.sweep_event)) frames_->reset();
    if (out.sweep_event == SweepEvent::added || out.sweep_event == SweepEvent::complete || is_restart(out.sweep_event))
      frames_->add(collector_.sector_of(out.survey.toolface_deg), frame.g, frame.h);
  }
  if (out.sweep_event == SweepEvent::complete) {
    if (tracker_) out.vector_event = solve_vector(frame);
    out.fit_event = refit(frame, out.vector_event);
    if (frames_) frames_->reset();
  }
  compensator_.sweep_progress(collector_.sectors_filled());
  out.fit_status = compensator_.status();
  out.sectors_filled = collector_.sectors_filled();
  out.sectors = collector_.sectors();

  if (detector_) {
    const StationEvent e = detector_->update(frame, out.survey);
    if (e != StationEvent::none) {
      take_station_survey(detector_->last(), frame.calibration);
      out.station_survey = true;
    }
  }

  const Survey& field_survey = out.has_vector ? out.vector_survey : out.survey;
  out.qc = check_survey_qc(out.survey.total_gravity, field_survey.total_field, field_survey.dip_deg,
                           config_.reference_field, config_.qc);

  const NorthReference& n = config_.north;
  out.azimuth_raw_true_deg = n.to_true(out.survey.azimuth_deg);
  out.azimuth_raw_grid_deg = n.to_grid(out.survey.azimuth_deg);
  out.azimuth_true_deg = n.to_true(out.correction.azimuth_deg);
  out.azimuth_grid_deg = n.to_grid(out.correction.azimuth_deg);
  out.azimuth_vector_true_deg = n.to_true(out.vector_survey.azimuth_deg);
  out.azimuth_vector_grid_deg = n.to_grid(out.vector_survey.azimuth_deg);
  return out;
}

}  // namespace mwd
