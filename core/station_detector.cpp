#include "core/station_detector.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mwd {

namespace {

std::int64_t seconds_to_ns(double s) noexcept { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// later - earlier for later >= earlier, without signed overflow on wild clock values.
std::int64_t elapsed_ns(std::int64_t later, std::int64_t earlier) noexcept {
  const std::uint64_t d = static_cast<std::uint64_t>(later) - static_cast<std::uint64_t>(earlier);
  return d > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
             ? std::numeric_limits<std::int64_t>::max()
             : static_cast<std::int64_t>(d);
}

}  // namespace

std::optional<ConfigProblem> StillConfig::check() const noexcept {
  // The upper bounds catch unit mistakes (mg for g, ms for s) as much as nonsense.
  if (auto p = check_range(Setting::still_time_s, still_time_s, 0.0, 3600.0, Ends::open_low, "seconds")) return p;
  if (auto p = check_range(Setting::still_max_toolface_change_deg, max_toolface_change_deg, 0.0, 180.0, Ends::open,
                           "degrees"))
    return p;
  if (auto p = check_range(Setting::still_gravity_tolerance_g, gravity_tolerance_g, 0.0, 0.1, Ends::open_low, "g"))
    return p;
  if (auto p = check_range(Setting::still_max_gravity_axis_change_g, max_gravity_axis_change_g, 0.0, 0.1,
                           Ends::open_low, "g"))
    return p;
  // The command ring is sized from this window: keep it bounded.
  return check_range(Setting::still_command_window_s, command_window_s, 0.0, 10.0, Ends::open_low, "seconds");
}

void StillConfig::validate() const { throw_if(check()); }

const char* to_string(StationEvent e) noexcept {
  switch (e) {
    case StationEvent::none: return "none";
    case StationEvent::survey_ready: return "survey_ready";
    case StationEvent::command_ready: return "command_ready";
  }
  return "unknown";
}

StationDetector::StationDetector(const StillConfig& config, double max_rate_hz) : config_(config) {
  config_.validate();
  if (!(max_rate_hz > 0.0 && max_rate_hz <= 10000.0))
    throw std::invalid_argument("max_rate_hz must be in (0, 10000] Hz");
  still_time_ns_ = seconds_to_ns(config_.still_time_s);
  command_window_ns_ = seconds_to_ns(config_.command_window_s);
  // One more than the window holds at the highest rate, for timing jitter.
  const auto capacity = static_cast<std::size_t>(std::ceil(config_.command_window_s * max_rate_hz)) + 1;
  ring_.assign(capacity, RingEntry{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, 0});
}

StationEvent StationDetector::update(const Frame& frame, const Survey& survey) noexcept {
  if (!survey.ok()) {
    restart_still_period();
    return StationEvent::none;
  }
  if (have_previous_) {
    if (frame.mono_ns < previous_mono_ns_) {
      ring_count_ = 0;
      ring_next_ = 0;
      restart_still_period();
    } else if (elapsed_ns(frame.mono_ns, previous_mono_ns_) >= still_time_ns_) {
      restart_still_period();
    }
  }
  have_previous_ = true;
  previous_mono_ns_ = frame.mono_ns;

  push_command_frame(frame);
  if (still_frames_ > 0 && !fits_still_period(frame, survey)) restart_still_period();
  add_to_still_period(frame, survey);

  if (command_pending_) {
    fill_command_survey();
    command_pending_ = false;
    return StationEvent::command_ready;
  }
  if (!surveyed_ && elapsed_ns(still_last_mono_ns_, still_first_mono_ns_) >= still_time_ns_) {
    fill_still_survey();
    surveyed_ = true;
    return StationEvent::survey_ready;
  }
  return StationEvent::none;
}

void StationDetector::request_survey(double md_m) noexcept {
  command_pending_ = true;
  if (std::isfinite(md_m)) next_md_m_ = md_m;
}

void StationDetector::set_next_depth(double md_m) noexcept {
  next_md_m_ = std::isfinite(md_m) ? md_m : std::numeric_limits<double>::quiet_NaN();
}

double StationDetector::still_seconds() const noexcept {
  if (still_frames_ == 0) return 0.0;
  return static_cast<double>(elapsed_ns(still_last_mono_ns_, still_first_mono_ns_)) * 1e-9;
}

void StationDetector::restart_still_period() noexcept {
  still_frames_ = 0;
  still_toolface_.clear();
  still_sum_g_.setZero();
  still_sum_h_.setZero();
  still_sum_total_gravity_ = 0.0;
  surveyed_ = false;
}

bool StationDetector::fits_still_period(const Frame& frame, const Survey& survey) const noexcept {
  // Held against the toolface of the kind the period started with: near the
  // 5 deg switch the reported kind can flip from frame to frame with noise,
  // and gravity and magnetic toolface differ by an azimuth-dependent offset.
  const double toolface =
      still_toolface_kind_ == ToolfaceKind::gravity ? survey.gravity_toolface_deg : survey.magnetic_toolface_deg;
  if (std::abs(angle_diff(toolface, still_toolface_.mean_deg())) > config_.max_toolface_change_deg) return false;
  const double n = static_cast<double>(still_frames_);
  if (std::abs(survey.total_gravity - still_sum_total_gravity_ / n) > config_.gravity_tolerance_g) return false;
  const Eigen::Vector3d mean_g = still_sum_g_ / n;
  return (frame.g - mean_g).cwiseAbs().maxCoeff() <= config_.max_gravity_axis_change_g;
}

void StationDetector::add_to_still_period(const Frame& frame, const Survey& survey) noexcept {
  if (still_frames_ == 0) {
    still_toolface_kind_ = survey.toolface_kind;
    still_first_mono_ns_ = frame.mono_ns;
    still_first_utc_ns_ = frame.utc_ns;
  }
  still_toolface_.add(still_toolface_kind_ == ToolfaceKind::gravity ? survey.gravity_toolface_deg
                                                                    : survey.magnetic_toolface_deg);
  still_sum_g_ += frame.g;
  still_sum_h_ += frame.h;
  still_sum_total_gravity_ += survey.total_gravity;
  still_last_mono_ns_ = frame.mono_ns;
  still_last_utc_ns_ = frame.utc_ns;
  ++still_frames_;
}

void StationDetector::push_command_frame(const Frame& frame) noexcept {
  ring_[ring_next_] = RingEntry{frame.g, frame.h, frame.mono_ns, frame.utc_ns};
  ring_next_ = (ring_next_ + 1) % ring_.size();
  if (ring_count_ < ring_.size()) ++ring_count_;
}

void StationDetector::fill_still_survey() noexcept {
  const double n = static_cast<double>(still_frames_);
  last_.g = still_sum_g_ / n;
  last_.h = still_sum_h_ / n;
  last_.frames = static_cast<std::uint32_t>(still_frames_);
  last_.first_mono_ns = still_first_mono_ns_;
  last_.first_utc_ns = still_first_utc_ns_;
  last_.last_mono_ns = still_last_mono_ns_;
  last_.last_utc_ns = still_last_utc_ns_;
  last_.md_m = take_next_depth();
  last_.trigger = SurveyTrigger::still;
}

void StationDetector::fill_command_survey() noexcept {
  // Newest first, back to the start of the window; the newest (this frame)
  // is always in it.
  const std::size_t capacity = ring_.size();
  const std::size_t newest = (ring_next_ + capacity - 1) % capacity;
  const std::int64_t end_ns = ring_[newest].mono_ns;
  Eigen::Vector3d sum_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_h = Eigen::Vector3d::Zero();
  std::size_t used = 0;
  std::size_t oldest = newest;
  for (std::size_t k = 0; k < ring_count_; ++k) {
    const std::size_t i = (newest + capacity - k) % capacity;
    if (elapsed_ns(end_ns, ring_[i].mono_ns) >= command_window_ns_) break;
    sum_g += ring_[i].g;
    sum_h += ring_[i].h;
    oldest = i;
    ++used;
  }
  const double n = static_cast<double>(used);
  last_.g = sum_g / n;
  last_.h = sum_h / n;
  last_.frames = static_cast<std::uint32_t>(used);
  last_.first_mono_ns = ring_[oldest].mono_ns;
  last_.first_utc_ns = ring_[oldest].utc_ns;
  last_.last_mono_ns = ring_[newest].mono_ns;
  last_.last_utc_ns = ring_[newest].utc_ns;
  last_.md_m = take_next_depth();
  last_.trigger = SurveyTrigger::command;
}

double StationDetector::take_next_depth() noexcept {
  const double md = next_md_m_;
  next_md_m_ = std::numeric_limits<double>::quiet_NaN();
  return md;
}

}  // namespace mwd
