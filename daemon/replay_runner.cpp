#include "daemon/replay_runner.hpp"

#include <algorithm>
#include <cmath>

#include "core/angles.hpp"
#include "daemon/station_survey_output.hpp"

namespace mwd::daemon {

namespace {
// a - b wrapped to [-180, 180).
double angle_diff(double a, double b) noexcept {
  double d = std::fmod(a - b + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}
}  // namespace

void ReplayRunner::Range::add(double az) noexcept {
  ++n;
  if (!any) {
    ref = az;
    lo = hi = 0.0;
    any = true;
    return;
  }
  const double d = angle_diff(az, ref);
  lo = std::min(lo, d);
  hi = std::max(hi, d);
}

void ReplayRunner::Range::merge(const Range& o) noexcept {
  if (!o.any) return;
  if (!any) {
    *this = o;
    return;
  }
  const double shift = angle_diff(o.ref, ref);
  lo = std::min(lo, o.lo + shift);
  hi = std::max(hi, o.hi + shift);
  n += o.n;
}

ReplayRunner::ReplayRunner(const DaemonConfig& config, const ReplayStart& start, Window window, bool live_lines,
                           Output output)
    : config_(config),
      stage_(config.pipeline.calibration, config.pipeline.processor),
      window_(window),
      live_lines_(live_lines),
      output_(std::move(output)),
      next_survey_id_(start.next_survey_id) {
  if (start.fit) {
    if (start.fit->vector) stage_.processor().restore_vector(*start.fit->vector);
    stage_.processor().restore(start.fit->fit);
  }
}

void ReplayRunner::line(LineClass cls, std::int64_t, LineSink::Format format, const void* ctx) noexcept {
  if (!printing_ || !output_.line) return;
  const std::size_t n = format(ctx, buf_, sizeof buf_);
  if (n) output_.line(cls, std::string_view(buf_, n));
}

bool ReplayRunner::feed(const record::Record& r) {
  if (past_end_) return false;
  switch (r.kind) {
    case record::RecordKind::frame:
      if (window_.to_utc_ns && r.frame.utc_ns > *window_.to_utc_ns) {
        past_end_ = true;
        return false;
      }
      process_frame(r.frame);
      break;
    case record::RecordKind::calibrate:
      stage_.processor().give_reference(r.value);
      ++summary_.commands_calibrate;
      break;
    case record::RecordKind::survey:
      stage_.processor().request_survey(r.value);
      ++summary_.commands_survey;
      break;
    case record::RecordKind::link_state:
      link_state_ = r.link_state;
      ++summary_.link_events[drivers::to_string(r.link_state)];
      break;
    case record::RecordKind::lost: summary_.lost_records += r.count; break;
  }
  return true;
}

void ReplayRunner::process_frame(const drivers::RawFrame& f) {
  printing_ = !window_.from_utc_ns || f.utc_ns >= *window_.from_utc_ns;
  // A gap: a jump in seq, or (a polled link numbers only the frames it got)
  // an interval over 1.5 sample periods, the period being the median of the
  // first intervals.
  if (last_seq_) {
    const std::int64_t interval = f.mono_ns - last_mono_ns_;
    if (intervals_.size() < kPeriodSamples) {
      intervals_.push_back(interval);
      if (intervals_.size() == kPeriodSamples) {
        std::vector<std::int64_t> sorted = intervals_;
        std::nth_element(sorted.begin(), sorted.begin() + kPeriodSamples / 2, sorted.end());
        period_ns_ = sorted[kPeriodSamples / 2];
      }
    }
    if (f.seq != *last_seq_ + 1) {
      ++summary_.gaps;
      if (f.seq > *last_seq_) summary_.frames_missing += f.seq - *last_seq_ - 1;
    } else if (period_ns_ > 0 && 2 * interval > 3 * period_ns_) {
      ++summary_.gaps;
      summary_.frames_missing +=
          static_cast<std::uint64_t>(std::llround(static_cast<double>(interval) / static_cast<double>(period_ns_))) - 1;
    }
  }
  last_seq_ = f.seq;
  last_mono_ns_ = f.mono_ns;
  if (summary_.frames == 0) summary_.first_utc_ns = f.utc_ns;
  summary_.last_utc_ns = f.utc_ns;
  const ProcessedFrame& p = stage_.process(f, live_lines_ && printing_, *this);
  ++summary_.frames;
  if (!p.survey.ok()) ++summary_.bad_frames;
  if (p.fit_event != FitEvent::none) {
    ++summary_.fits[to_string(p.fit_event)];
    (p.fit_event == FitEvent::installed ? fits_installed_ : fits_refused_)++;
  }
  if (p.vector_event != VectorEvent::none) ++summary_.vectors[to_string(p.vector_event)];
  track_station(p);
  if (p.station_survey) {
    StationSurvey s = stage_.station_survey();
    s.id = next_survey_id_++;
    ++summary_.surveys;
    if (!s.qc.pass()) ++summary_.qc_failures;
    if (printing_) {
      if (output_.station) output_.station(s);
      if (output_.line) output_.line(LineClass::station, format_station_line(s, true, ""));
    }
  }
}

void ReplayRunner::track_station(const ProcessedFrame& p) {
  // The frames of the sweep in progress; they join a station when it completes.
  if (p.sweep_event == SweepEvent::added || p.sweep_event == SweepEvent::complete) {
    if (p.survey.ok() && p.survey.azimuth_defined) {
      sweep_raw_.add(p.survey.azimuth_deg);
      if (p.model != CorrectionModel::none) sweep_corrected_.add(p.correction.azimuth_deg);
    }
  } else if (is_restart(p.sweep_event)) {
    sweep_raw_ = {};
    sweep_corrected_ = {};
  }
  if (p.sweep_event != SweepEvent::complete || !sweep_raw_.any) return;
  const double inc = p.survey.inclination_deg;
  const double az = wrap_360(sweep_raw_.ref + 0.5 * (sweep_raw_.lo + sweep_raw_.hi));
  const StationTolerance& tol = config_.pipeline.processor.station;
  const bool same = station_ && std::abs(inc - station_->inclination_deg) <= tol.inclination_deg &&
                    std::abs(angle_diff(az, station_azimuth_deg_)) <= tol.azimuth_deg;
  if (!same) {
    close_station();
    station_ = ReplayStation{};
    station_->first_seq = p.frame.seq;
    station_->first_utc_ns = p.frame.utc_ns;
    station_->inclination_deg = inc;
    station_azimuth_deg_ = az;
    station_raw_ = {};
    station_corrected_ = {};
  }
  station_->last_seq = p.frame.seq;
  ++station_->sweeps;
  station_->frames += sweep_raw_.n;
  station_raw_.merge(sweep_raw_);
  station_corrected_.merge(sweep_corrected_);
  station_->raw_spread_deg = station_raw_.spread();
  station_->corrected_spread_deg = station_corrected_.any ? station_corrected_.spread() : std::nan("");
  station_->model = p.model;
  sweep_raw_ = {};
  sweep_corrected_ = {};
}

void ReplayRunner::close_station() {
  if (station_) summary_.stations.push_back(*station_);
  station_.reset();
}

void ReplayRunner::finish() {
  close_station();
  if (output_.line) {
    const StatusReport s = status("replay");
    char buf[kStatusLineCapacity];
    const std::size_t n = format_status(s, buf, sizeof buf);
    if (n) output_.line(LineClass::status, std::string_view(buf, n));
  }
}

StatusReport ReplayRunner::status(std::string_view link_description) const {
  StatusReport s;
  s.utc_ns = summary_.last_utc_ns;
  s.uptime_s = static_cast<double>(summary_.last_utc_ns - summary_.first_utc_ns) * 1e-9;
  s.link_description = std::string(link_description);
  s.link_state = link_state_;
  s.link.frames = summary_.frames;
  s.frames_processed = summary_.frames;
  s.bad_frames = summary_.bad_frames;
  s.fits_installed = fits_installed_;
  s.fits_refused = fits_refused_;
  s.has_fit = stage_.last().correction.has_fit;
  s.fit_stale = stage_.last().correction.stale;
  s.sectors_filled = stage_.last().sectors_filled;
  s.sectors = config_.pipeline.processor.sweep.sectors;
  s.replay = true;  // a replay's STATUS never passes for live
  s.calibration = calibration_status(stage_.calibration());
  s.calibration.has_frame = summary_.frames > 0;
  s.calibration.last = stage_.last().frame.calibration;
  return s;
}

}  // namespace mwd::daemon
