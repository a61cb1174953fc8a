#include "daemon/station_survey_output.hpp"

#include <cmath>
#include <cstdio>

#include "core/survey.hpp"
#include "survey_log/survey_record.hpp"
#include "text/json_writer.hpp"

namespace mwd::daemon {

std::string format_station_line(const StationSurvey& s, bool logged, std::string_view error) {
  const std::string record = survey_log::survey_to_json_line(s);
  std::string out;
  text::JsonWriter w(out);
  w.begin().field("class", "STATION").field("logged", logged);
  if (!logged) w.field("error", error);
  w.raw_field("survey", std::string_view(record).substr(0, record.size() - 1)).end();  // the record without its '\n'
  w.finish_line();
  return out;
}

Snapshot station_survey_snapshot(const StationSurvey& s) {
  const Survey raw = compute_survey(s.g, s.h);
  Snapshot snap;
  snap.frames = s.frames;
  snap.utc_ns = s.utc_ns;
  snap.valid = raw.ok();
  snap.azimuth_defined = s.azimuth_defined;
  snap.inclination_deg = s.inclination_deg;
  snap.azimuth_raw_deg = s.azimuth_raw_deg;
  snap.azimuth_deg = s.azimuth_compensated_deg;
  snap.azimuth_true_deg = s.azimuth_true_deg;
  snap.azimuth_grid_deg = s.azimuth_grid_deg;
  snap.toolface_deg = s.toolface_deg;
  snap.toolface_magnetic = s.toolface_kind == ToolfaceKind::magnetic;
  snap.gravity_toolface_deg = raw.gravity_toolface_deg;
  snap.magnetic_toolface_deg = raw.magnetic_toolface_deg;
  snap.total_gravity = s.total_gravity;
  snap.total_field = s.total_field;
  snap.dip_deg = s.dip_deg;
  return snap;
}

std::string station_survey_summary(const StationSurvey& s) {
  char depth[48] = "";
  if (std::isfinite(s.md_m)) std::snprintf(depth, sizeof depth, ", MD %.2f m", s.md_m);
  std::string qc = s.qc.pass() ? "QC ok" : "QC FAILED:";
  char part[64];
  if (s.qc.gravity.checked && !s.qc.gravity.pass) {
    std::snprintf(part, sizeof part, " G %+.4f g", s.qc.gravity.error());
    qc += part;
  }
  if (s.qc.field.checked && !s.qc.field.pass) {
    std::snprintf(part, sizeof part, " B %+.0f nT", s.qc.field.error());
    qc += part;
  }
  if (s.qc.dip.checked && !s.qc.dip.pass) {
    std::snprintf(part, sizeof part, " dip %+.3f deg", s.qc.dip.error());
    qc += part;
  }
  char line[256];
  if (s.azimuth_defined)
    std::snprintf(line, sizeof line, "survey %llu (%s%s): inc %.2f, azi %.2f true (%s), %s",
                  static_cast<unsigned long long>(s.id), to_string(s.trigger), depth, s.inclination_deg,
                  s.azimuth_true_deg, to_string(s.model), qc.c_str());
  else
    std::snprintf(line, sizeof line, "survey %llu (%s%s): inc %.2f, azimuth undefined (near vertical), %s",
                  static_cast<unsigned long long>(s.id), to_string(s.trigger), depth, s.inclination_deg, qc.c_str());
  return line;
}

}  // namespace mwd::daemon
