#include "daemon/display_protocol.hpp"

#include <cstring>

#include "text/json_writer.hpp"
#include "text/utc_time.hpp"

namespace mwd::daemon {

using text::JsonWriter;

namespace {

// Every line's "time": UTC with microseconds.
void time_field(JsonWriter& w, std::int64_t utc_ns) noexcept {
  char time[text::kUtcTextMax];
  w.field("time", std::string_view(time, text::format_utc_time(utc_ns, text::UtcForm::iso_micro, time)));
}

}  // namespace

std::size_t format_version(char* buf, std::size_t cap, std::string_view release) {
  JsonWriter w(buf, cap);
  w.begin()
      .field("class", "VERSION")
      .field("release", release)
      .field("proto_major", kProtoMajor)
      .field("proto_minor", kProtoMinor)
      .end();
  return w.finish_line();
}

std::size_t format_survey(const ProcessedFrame& p, std::uint64_t fit_id, char* buf, std::size_t cap) noexcept {
  JsonWriter w(buf, cap);
  w.begin().field("class", "SURVEY");
  time_field(w, p.frame.utc_ns);
  w.field("seq", p.frame.seq);
  const Survey& s = p.survey;
  w.field("valid", s.ok());
  if (!s.ok()) {
    w.field("reason", to_string(s.status));
  } else {
    w.field("inc", s.inclination_deg, 4);
    w.object("azi_raw")
        .field("mag", s.azimuth_deg, 4)
        .field("true", p.azimuth_raw_true_deg, 4)
        .field("grid", p.azimuth_raw_grid_deg, 4)
        .end();
    w.object("azi")
        .field("mag", p.correction.azimuth_deg, 4)
        .field("true", p.azimuth_true_deg, 4)
        .field("grid", p.azimuth_grid_deg, 4)
        .end();
    w.field("delta", p.correction.delta_deg, 4);
    w.field("toolface", s.toolface_deg, 3).field("toolface_kind", to_string(s.toolface_kind));
    w.field("gtf", s.gravity_toolface_deg, 3).field("mtf", s.magnetic_toolface_deg, 3);
    w.field("g", s.total_gravity, 5).field("b", s.total_field, 2).field("dip", s.dip_deg, 4);
    if (p.has_vector && p.vector_survey.ok()) {
      w.object("azi_vec")
          .field("mag", p.vector_survey.azimuth_deg, 4)
          .field("true", p.azimuth_vector_true_deg, 4)
          .field("grid", p.azimuth_vector_grid_deg, 4)
          .end();
      w.field("b_vec", p.vector_survey.total_field, 2).field("dip_vec", p.vector_survey.dip_deg, 4);
    } else {
      w.null_field("azi_vec");
    }
    w.field("model", to_string(p.model));
    // QC errors (measured minus expected); null where the check is not made.
    const auto err = [&w](std::string_view key, const QcCheck& c, int decimals) {
      if (c.checked)
        w.field(key, c.error(), decimals);
      else
        w.null_field(key);
    };
    w.object("qc").field("pass", p.qc.pass());
    err("g_err", p.qc.gravity, 5);
    err("b_err", p.qc.field, 1);
    err("dip_err", p.qc.dip, 3);
    w.end();
  }
  if (p.correction.has_fit)
    w.field("fit_id", fit_id);
  else
    w.null_field("fit_id");
  // The tool's temperature (null: the link carries none, and the
  // calibration's reference temperature was used).
  if (p.frame.calibration.temperature_known)
    w.field("temp_c", p.frame.calibration.temperature_c, 2);
  else
    w.null_field("temp_c");
  w.object("flags")
      .field("azimuth_undefined", s.ok() && !s.azimuth_defined)
      .field("fit_stale", p.correction.has_fit && p.correction.stale)
      .field("no_fit", !p.correction.has_fit)
      .field("qc_gravity", s.ok() && p.qc.gravity.checked && !p.qc.gravity.pass)
      .field("qc_field", s.ok() && p.qc.field.checked && !p.qc.field.pass)
      .field("qc_dip", s.ok() && p.qc.dip.checked && !p.qc.dip.pass)
      .field("calibration_temperature", p.frame.calibration.out_of_range)
      .field("calibration_expired", p.frame.calibration.expired)
      .end();
  w.end();
  return w.finish_line();
}

std::size_t format_fit(const FrameProcessor& proc, FitEvent event, std::int64_t utc_ns, char* buf,
                       std::size_t cap) noexcept {
  static constexpr const char* kNames[] = {"a0", "a1", "b1", "a2", "b2", "a3", "b3",
                                           "a4", "b4", "a5", "b5", "a6", "b6"};
  const SweepFit& sf = proc.last_sweep_fit();
  const Sweep& sweep = proc.last_sweep();
  JsonWriter w(buf, cap);
  w.begin().field("class", "FIT");
  time_field(w, utc_ns);
  w.field("accepted", event == FitEvent::installed);
  if (event != FitEvent::installed) {
    w.field("reason", event == FitEvent::refused_fit ? to_string(sf.fit.status) : to_string(event));
  } else {
    w.field("fit_id", proc.compensator().fit().id);
  }
  const int order = proc.config().sweep.order;
  w.field("order", order);
  if (sf.fit.ok()) {
    w.object("coefficients");
    for (int i = 0; i < trig_coefficient_count(order); ++i)
      w.field(kNames[i], sf.fit.polynomial.coefficients[static_cast<std::size_t>(i)], 9);
    w.end();
  } else {
    w.null_field("coefficients");
  }
  w.field("rank", sf.fit.rank).field("condition", sf.fit.condition, 4);
  w.object("reference")
      .field("mode", to_string(sf.reference.mode))
      .field("azimuth", sf.reference.azimuth_deg, 4)
      .field("given", sf.reference.given);
  if (sf.reference.fallback_reason) w.field("note", sf.reference.fallback_reason);
  w.end();
  w.object("station").field("inc", sf.station_inclination_deg, 4).field("azi", sf.station_azimuth_deg, 4).end();
  w.object("residual_before").field("max", sf.before_max_abs_deg, 4).field("rms", sf.before_rms_deg, 4).end();
  w.object("residual_after").field("max", sf.fit.residual_max_abs, 4).field("rms", sf.fit.residual_rms, 4).end();
  w.field("samples", sweep.samples).field("sectors", sweep.sectors);
  w.end();
  return w.finish_line();
}

std::size_t format_vector(const FrameProcessor& proc, VectorEvent event, std::int64_t utc_ns, char* buf,
                          std::size_t cap) noexcept {
  const VectorTracker* v = proc.vector();
  if (v == nullptr) return 0;
  const VectorFit& fit = v->last_fit();
  JsonWriter w(buf, cap);
  w.begin().field("class", "VECTOR");
  time_field(w, utc_ns);
  w.field("event", to_string(event)).field("accepted", event == VectorEvent::installed);
  if (event != VectorEvent::installed) w.field("reason", v->last_reason());
  if (fit.ok()) {
    w.object("solve")
        .field("bias_x", fit.bias.x(), 1)
        .field("bias_y", fit.bias.y(), 1)
        .field("bias_z", fit.bias.z(), 1)
        .field("sigma_x", fit.bias_sigma.x(), 1)
        .field("sigma_y", fit.bias_sigma.y(), 1)
        .field("sigma_z", fit.bias_sigma.z(), 1)
        .field("residual_rms", fit.residual_rms, 2)
        .field("iterations", fit.iterations)
        .field("weak", fit.weak)
        .field("stations", static_cast<std::uint64_t>(fit.stations.size()));
    // The newest station: the one this sweep was taken at.
    const VectorStationResult& st = fit.stations.back();
    w.field("inc", st.inclination_deg, 3).field("azi", st.azimuth_deg, 4).field("azi_sigma", st.azimuth_sigma_deg, 4);
    w.end();
  } else {
    w.null_field("solve");
  }
  const VectorSolution& sol = v->solution();
  if (sol.valid) {
    w.object("in_force")
        .field("id", sol.id)
        .field("bias_x", sol.bias.x(), 1)
        .field("bias_y", sol.bias.y(), 1)
        .field("bias_z", sol.bias.z(), 1)
        .field("stations", sol.stations)
        .end();
  } else {
    w.null_field("in_force");
  }
  w.object("reference").field("total", v->reference().total, 1).field("dip", v->reference().dip_deg, 3).end();
  w.end();
  return w.finish_line();
}

std::size_t format_sweep(const ProcessedFrame& p, std::uint64_t filled_mask, std::uint64_t samples, char* buf,
                         std::size_t cap) noexcept {
  JsonWriter w(buf, cap);
  w.begin()
      .field("class", "SWEEP")
      .field("filled", p.sectors_filled)
      .field("sectors", p.sectors)
      .field("mask", filled_mask)
      .field("samples", samples)
      .field("event", to_string(p.sweep_event))
      .end();
  return w.finish_line();
}

CalibrationStatus calibration_status(const ToolCalibration& c) {
  CalibrationStatus s;
  s.id = c.id;
  s.from_file = c.source == ToolCalibration::Source::file;
  if (s.from_file) {
    s.serial = c.serial;
    s.valid_until = c.valid_until;
    s.temp_min_c = c.temp_min_c;
    s.temp_max_c = c.temp_max_c;
  }
  s.reference_temp_c = c.reference_temp_c;
  return s;
}

namespace {
// "calibration": the calibration in force; for a file also its serial,
// valid-until day and temperature range, and for the last frame the
// temperature it was calibrated at and where that came from ("tool", or
// "reference" when the link carries no temperature).
void calibration_object(JsonWriter& w, const CalibrationStatus& c) {
  w.object("calibration").field("id", c.id).field("source", c.from_file ? "file" : "configuration");
  if (c.from_file) {
    w.field("serial", c.serial).field("valid_until", c.valid_until);
    w.field("min_c", c.temp_min_c, 1).field("max_c", c.temp_max_c, 1);
  }
  w.field("reference_c", c.reference_temp_c, 1);
  if (c.has_frame) {
    w.field("temperature_source", c.last.temperature_known ? "tool" : "reference");
    w.field("temperature_c", c.last.temperature_c, 2);
    w.field("out_of_range", c.last.out_of_range).field("expired", c.last.expired);
  } else {
    w.null_field("temperature_source");
  }
  w.end();
}
}  // namespace

std::size_t format_status(const StatusReport& s, char* buf, std::size_t cap) noexcept {
  JsonWriter w(buf, cap);
  w.begin().field("class", "STATUS");
  time_field(w, s.utc_ns);
  w.field("uptime_s", s.uptime_s, 1);
  w.object("link")
      .field("state", to_string(s.link_state))
      .field("device", s.link_description)
      .field("error", s.link_error)
      .field("frames", s.link.frames)
      .field("polls", s.link.polls)
      .field("timeouts", s.link.timeouts)
      .field("crc_errors", s.link.crc_errors)
      .field("exceptions", s.link.exceptions)
      .field("bus_errors", s.link.bus_errors)
      .field("kernel_drops", s.link.kernel_drops)
      .field("unpaired_dropped", s.link.unpaired_dropped)
      .field("bad_frames", s.link.bad_frames)
      .field("reconnects", s.link.reconnects)
      .end();
  w.field("frames", s.frames_processed)
      .field("bad_surveys", s.bad_frames)
      .field("ring_drops", s.ring_drops)
      .field("output_drops", s.output_drops)
      .field("fits", s.fits_installed)
      .field("fits_refused", s.fits_refused)
      .field("has_fit", s.has_fit)
      .field("fit_stale", s.fit_stale)
      .field("sectors_filled", s.sectors_filled)
      .field("sectors", s.sectors)
      .field("clients", s.clients)
      .field("clients_dropped", s.clients_dropped)
      .field("bad_commands", s.bad_commands);
  w.object("state")
      .field("writable", s.state_writable)
      .field("fit_save_errors", s.fit_save_errors)
      .field("surveys_refused", s.surveys_refused)
      .end();
  w.field("mode", s.replay ? "replay" : "live");
  calibration_object(w, s.calibration);
  w.object("record").field("enabled", s.record.enabled);
  if (s.record.enabled) {
    // The file's name only, and at most 160 bytes of the error: STATUS must fit its line.
    const std::string_view file = std::string_view(s.record.file).substr(s.record.file.rfind('/') + 1);
    w.field("recording", s.record.recording)
        .field("file", file)
        .field("files", s.record.files)
        .field("bytes", s.record.set_bytes)
        .field("records", s.record.records)
        .field("lost", s.record.lost)
        .field("write_errors", s.record.write_errors);
    if (!s.record.error.empty()) w.field("error", std::string_view(s.record.error).substr(0, 160));
  }
  w.end();
  w.end();
  return w.finish_line();
}

std::size_t format_error(std::string_view message, std::string_view detail, char* buf, std::size_t cap) noexcept {
  JsonWriter w(buf, cap);
  w.begin().field("class", "ERROR").field("message", message);
  if (!detail.empty()) w.field("detail", detail);
  w.end();
  return w.finish_line();
}

}  // namespace mwd::daemon

namespace mwd::daemon {

std::size_t mark_replay(char* line, std::size_t len, std::size_t cap) noexcept {
  static constexpr std::string_view member = ",\"replay\":true}\n";
  if (len < 2 || line[len - 1] != '\n' || line[len - 2] != '}' || len - 2 + member.size() > cap) return len;
  std::memcpy(line + len - 2, member.data(), member.size());
  return len - 2 + member.size();
}

}  // namespace mwd::daemon
