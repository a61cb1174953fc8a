#include "daemon/frame_stage.hpp"

#include <algorithm>
#include <limits>

namespace mwd::daemon {

FrameStage::FrameStage(const ToolCalibration& calibration, const ProcessorConfig& processor)
    : calibration_(calibration), processor_(processor) {}

const ProcessedFrame& FrameStage::process(const drivers::RawFrame& raw, bool live_lines, LineSink& sink) noexcept {
  Frame f;
  f.mono_ns = raw.mono_ns;
  f.utc_ns = raw.utc_ns;
  f.seq = raw.seq;
  const double temp_c = raw.temperature == drivers::kNoTemperature ? std::numeric_limits<double>::quiet_NaN()
                                                                   : static_cast<double>(raw.temperature) / 100.0;
  f.calibration = calibration_.qc(temp_c, raw.utc_ns);
  const double t = f.calibration.temperature_c;
  f.g = calibration_.gravity(Eigen::Vector3d(raw.g[0], raw.g[1], raw.g[2]), t);
  f.h = calibration_.field(Eigen::Vector3d(raw.h[0], raw.h[1], raw.h[2]), t);
  last_ = processor_.process(f);
  const ProcessedFrame& p = last_;

  if (live_lines) {
    const std::uint64_t fit_id = processor_.compensator().fit().id;
    sink.emit(LineClass::survey, f.mono_ns,
              [&](char* b, std::size_t n) noexcept { return format_survey(p, fit_id, b, n); });
  }
  if (p.sectors_filled != last_filled_ || is_restart(p.sweep_event) || p.sweep_event == SweepEvent::complete) {
    last_filled_ = p.sectors_filled;
    if (live_lines) {
      const SweepCollector& c = processor_.collector();
      sink.emit(LineClass::sweep, f.mono_ns,
                [&](char* b, std::size_t n) noexcept { return format_sweep(p, c.filled_mask(), c.samples(), b, n); });
    }
  }
  if (p.fit_event != FitEvent::none)
    sink.emit(LineClass::fit, f.mono_ns,
              [&](char* b, std::size_t n) noexcept { return format_fit(processor_, p.fit_event, f.utc_ns, b, n); });
  if (p.vector_event != VectorEvent::none)
    sink.emit(LineClass::vector, f.mono_ns, [&](char* b, std::size_t n) noexcept {
      return format_vector(processor_, p.vector_event, f.utc_ns, b, n);
    });
  return p;
}

StationSurvey FrameStage::station_survey() const noexcept {
  StationSurvey s = processor_.last_station_survey();
  const std::size_t n = std::min(calibration_.id.size(), kMaxCalibrationIdLength);
  std::copy_n(calibration_.id.data(), n, s.calibration_id.data());
  s.calibration_id[n] = '\0';
  return s;
}

Snapshot FrameStage::snapshot(std::uint64_t frames) const noexcept {
  const ProcessedFrame& p = last_;
  Snapshot s;
  s.seq = p.frame.seq;
  s.frames = frames;
  s.mono_ns = p.frame.mono_ns;
  s.utc_ns = p.frame.utc_ns;
  s.valid = p.survey.ok();
  s.azimuth_defined = p.survey.ok() && p.survey.azimuth_defined;
  s.inclination_deg = p.survey.inclination_deg;
  s.azimuth_raw_deg = p.survey.azimuth_deg;
  s.azimuth_raw_true_deg = p.azimuth_raw_true_deg;
  s.azimuth_raw_grid_deg = p.azimuth_raw_grid_deg;
  s.azimuth_deg = p.correction.azimuth_deg;
  s.azimuth_true_deg = p.azimuth_true_deg;
  s.azimuth_grid_deg = p.azimuth_grid_deg;
  s.toolface_deg = p.survey.toolface_deg;
  s.toolface_magnetic = p.survey.toolface_kind == ToolfaceKind::magnetic;
  s.gravity_toolface_deg = p.survey.gravity_toolface_deg;
  s.magnetic_toolface_deg = p.survey.magnetic_toolface_deg;
  s.total_gravity = p.survey.total_gravity;
  s.total_field = p.survey.total_field;
  s.dip_deg = p.survey.dip_deg;
  s.has_fit = p.correction.has_fit;
  s.fit_stale = p.correction.has_fit && p.correction.stale;
  s.fit_id = p.correction.has_fit ? processor_.compensator().fit().id : 0;
  s.fit_residual_rms_deg = p.correction.has_fit ? processor_.compensator().fit().residual_after_rms_deg : 0.0;
  s.sectors_filled = p.sectors_filled;
  s.sectors = p.sectors;
  s.has_vector = p.has_vector && p.vector_survey.ok();
  s.azimuth_vector_deg = p.vector_survey.azimuth_deg;
  s.azimuth_vector_true_deg = p.azimuth_vector_true_deg;
  s.azimuth_vector_grid_deg = p.azimuth_vector_grid_deg;
  s.qc_gravity_fail = p.qc.gravity.checked && !p.qc.gravity.pass;
  s.qc_field_fail = p.qc.field.checked && !p.qc.field.pass;
  s.qc_dip_fail = p.qc.dip.checked && !p.qc.dip.pass;
  s.temperature_known = p.frame.calibration.temperature_known;
  s.temperature_c = p.frame.calibration.temperature_c;
  s.calibration_out_of_range = p.frame.calibration.out_of_range;
  s.calibration_expired = p.frame.calibration.expired;
  s.station_surveys = processor_.station_surveys();
  s.still_s = processor_.still_seconds();
  return s;
}

}  // namespace mwd::daemon
