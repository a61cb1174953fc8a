#include "core/frame_processor.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/angles.hpp"

namespace mwd {

double NorthReference::to_true(double magnetic_deg) const noexcept {
  return wrap_360(magnetic_deg + declination_deg);
}
double NorthReference::to_grid(double magnetic_deg) const noexcept {
  return wrap_360(magnetic_deg + declination_deg - grid_convergence_deg);
}

void ProcessorConfig::validate() const {
  sweep.validate();
  station.validate();
  if (!(survey.azimuth_min_inclination_deg >= 0.0 && survey.azimuth_min_inclination_deg < 45.0))
    throw std::invalid_argument("survey.azimuth_min_inclination_deg must be in [0, 45)");
  if (!(survey.gravity_toolface_min_inclination_deg >= 0.0 &&
        survey.gravity_toolface_min_inclination_deg < 45.0))
    throw std::invalid_argument("survey.gravity_toolface_min_inclination_deg must be in [0, 45)");
  if (!(fit_limits.max_condition >= 1.0))
    throw std::invalid_argument("fit.max_condition must be at least 1");
  if (!(max_fit_residual_rms_deg > 0.0))
    throw std::invalid_argument("fit.max_residual_rms_deg must be positive");
  if (reference_azimuth_deg && !std::isfinite(*reference_azimuth_deg))
    throw std::invalid_argument("reference.azimuth_deg must be a finite number");
  if (!std::isfinite(north.declination_deg) || std::abs(north.declination_deg) > 180.0)
    throw std::invalid_argument("north.declination_deg must be in [-180, 180]");
  if (!std::isfinite(north.grid_convergence_deg) || std::abs(north.grid_convergence_deg) > 10.0)
    throw std::invalid_argument("north.grid_convergence_deg must be in [-10, 10]");
}

const char* to_string(FitEvent e) noexcept {
  switch (e) {
    case FitEvent::none: return "none";
    case FitEvent::installed: return "installed";
    case FitEvent::refused_fit: return "refused: fit not determined";
    case FitEvent::refused_residual: return "refused: residual above bound";
    case FitEvent::refused_given_reference:
      return "refused: would replace a fit made with a given reference";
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
  if (config_.reference_azimuth_deg)
    reference_.give(*config_.reference_azimuth_deg, last_inclination_deg_,
                    config_.station.inclination_deg);
}

void FrameProcessor::give_reference(double azimuth_deg) noexcept {
  reference_.give(azimuth_deg, last_inclination_deg_, config_.station.inclination_deg);
}

InstallResult FrameProcessor::restore(const ActiveFit& fit) noexcept {
  const InstallResult r = compensator_.install(fit);
  if (r == InstallResult::installed && fit.id >= next_fit_id_) next_fit_id_ = fit.id + 1;
  return r;
}

FitEvent FrameProcessor::refit(const Frame& frame) noexcept {
  const Sweep& sweep = collector_.sweep();
  last_fit_ = fit_sweep(sweep, reference_.for_sweep(sweep), config_.sweep.order,
                        config_.fit_limits);
  if (!last_fit_.fit.ok()) {
    ++fits_refused_;
    return FitEvent::refused_fit;
  }
  if (last_fit_.fit.residual_rms > config_.max_fit_residual_rms_deg) {
    ++fits_refused_;
    return FitEvent::refused_residual;
  }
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
  if (compensator_.install(fit) != InstallResult::installed) {
    ++fits_refused_;
    return FitEvent::refused_given_reference;
  }
  ++next_fit_id_;
  ++fits_installed_;
  was_stale_ = false;
  return FitEvent::installed;
}

ProcessedFrame FrameProcessor::process(const Frame& frame) noexcept {
  ProcessedFrame out;
  out.frame = frame;
  out.survey = compute_survey(frame.g, frame.h, config_.survey);
  if (out.survey.ok()) last_inclination_deg_ = out.survey.inclination_deg;
  out.correction = compensator_.correct(out.survey);
  if (out.correction.stale && !was_stale_) reference_.station_left();
  was_stale_ = out.correction.stale;

  out.sweep_event = collector_.add(out.survey, frame.mono_ns);
  if (out.sweep_event == SweepEvent::complete) out.fit_event = refit(frame);
  out.sectors_filled = collector_.sectors_filled();
  out.sectors = collector_.sectors();

  const NorthReference& n = config_.north;
  out.azimuth_raw_true_deg = n.to_true(out.survey.azimuth_deg);
  out.azimuth_raw_grid_deg = n.to_grid(out.survey.azimuth_deg);
  out.azimuth_true_deg = n.to_true(out.correction.azimuth_deg);
  out.azimuth_grid_deg = n.to_grid(out.correction.azimuth_deg);
  return out;
}

}  // namespace mwd
