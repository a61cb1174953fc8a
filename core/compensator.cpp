#include "core/compensator.hpp"

#include <cmath>

namespace mwd {

std::optional<ConfigProblem> StationTolerance::check() const noexcept {
  if (auto p = check_range(Setting::station_inclination_deg, inclination_deg, 0.0, 90.0, Ends::open_low)) return p;
  if (auto p = check_range(Setting::station_azimuth_deg, azimuth_deg, 0.0, 180.0, Ends::open_low)) return p;
  if (auto p = check_range(Setting::station_hysteresis, hysteresis, 0.0, 1.0, Ends::open)) return p;
  return check_range(Setting::station_window_frames, window_frames, 1.0, 100000.0, Ends::closed);
}

void StationTolerance::validate() const { throw_if(check()); }

const char* to_string(InstallResult r) noexcept {
  switch (r) {
    case InstallResult::installed: return "installed";
    case InstallResult::refused_would_replace_given_reference:
      return "refused: a sweep-mean fit may not replace a fit made with a given reference at "
             "the same station";
    case InstallResult::refused_vector_basis:
      return "refused: the fit was made on top of a vector model that is not in force";
  }
  return "unknown";
}

Compensator::Compensator(const StationTolerance& tolerance) : tol_(tolerance) {
  tol_.validate();
  window_.resize(tol_.window_frames);
}

void Compensator::reset_window() noexcept {
  head_ = filled_ = 0;
  inc_sum_ = 0.0;
  az_.clear();
}

void Compensator::clear() noexcept {
  fit_ = {};
  reset_window();
  lifecycle_.set_status(FitStatus::no_fit);
}

void Compensator::sweep_progress(int sectors_filled) noexcept {
  const FitStatus s = status();
  if (s == FitStatus::no_fit || s == FitStatus::fitting)
    lifecycle_.set_status(sectors_filled > 0 ? FitStatus::fitting : FitStatus::no_fit);
}

void Compensator::refuse(bool drop_fit) noexcept {
  if (has_fit() && !drop_fit) return;
  fit_ = {};
  reset_window();
  lifecycle_.set_status(FitStatus::refused);
}

InstallResult Compensator::install(const ActiveFit& fit) noexcept {
  if (status() == FitStatus::active && fit_.reference_given && !fit.reference_given)
    return InstallResult::refused_would_replace_given_reference;
  fit_ = fit;
  reset_window();
  lifecycle_.set_status(FitStatus::active);
  return InstallResult::installed;
}

double Compensator::window_inclination_deg() const noexcept {
  return filled_ == 0 ? 0.0 : inc_sum_ / static_cast<double>(filled_);
}

void Compensator::push(const Survey& s, double azimuth_deg) noexcept {
  if (filled_ == window_.size()) {  // drop the oldest
    const Sample& old = window_[head_];
    inc_sum_ -= old.inclination;
    if (old.has_azimuth) az_.remove_unit(old.az_cos, old.az_sin);
    --filled_;
  }
  Sample& n = window_[head_];
  n.inclination = s.inclination_deg;
  n.has_azimuth = s.azimuth_defined;
  if (n.has_azimuth) {
    const double r = deg_to_rad(azimuth_deg);
    n.az_cos = std::cos(r);
    n.az_sin = std::sin(r);
    az_.add_unit(n.az_cos, n.az_sin);
  }
  inc_sum_ += n.inclination;
  head_ = (head_ + 1) % window_.size();
  ++filled_;
}

void Compensator::update_stale() noexcept {
  const double d_inc = std::abs(window_inclination_deg() - fit_.station_inclination_deg);
  // Near vertical there is no azimuth to compare; inclination alone decides.
  const double d_az = az_.count() > 0 ? std::abs(angle_diff(az_.mean_deg(), fit_.station_azimuth_deg)) : 0.0;
  if (status() == FitStatus::active) {
    if (d_inc > tol_.inclination_deg || d_az > tol_.azimuth_deg) lifecycle_.set_status(FitStatus::stale);
  } else if (d_inc < tol_.inclination_deg * tol_.hysteresis && d_az < tol_.azimuth_deg * tol_.hysteresis) {
    lifecycle_.set_status(FitStatus::active);
  }
}

Correction Compensator::correct(const Survey& s) noexcept {
  Correction c;
  c.azimuth_deg = s.azimuth_deg;
  if (!has_fit() || !s.ok()) {
    c.has_fit = has_fit();
    c.stale = stale();
    return c;
  }
  c.has_fit = true;
  c.delta_deg = fit_.polynomial.evaluate_deg(s.toolface_deg);
  c.azimuth_deg = wrap_360(s.azimuth_deg + c.delta_deg);
  push(s, c.azimuth_deg);
  update_stale();
  c.stale = stale();
  return c;
}

}  // namespace mwd
