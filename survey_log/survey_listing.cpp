#include "survey_log/survey_listing.hpp"

#include <cmath>
#include <limits>
#include <ostream>

#include "survey_log/survey_record.hpp"
#include "text/json_number.hpp"
#include "text/utc_time.hpp"

namespace mwd::survey_log {

double dls_course_length(LengthUnit u) noexcept { return u == LengthUnit::foot ? 100.0 : 30.0; }

const char* unit_suffix(LengthUnit u) noexcept { return u == LengthUnit::foot ? "ft" : "m"; }

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return {};
  char buf[text::kJsonNumberMax];
  return std::string(buf, text::format_json_fixed(v, decimals, buf));
}

std::vector<std::optional<WellpathPoint>> survey_wellpath(const std::vector<StationSurvey>& surveys,
                                                          const WellpathSettings& w) {
  const double per_metre = w.units == LengthUnit::foot ? 1.0 / kMetresPerFoot : 1.0;
  std::vector<WellpathStation> stations;
  stations.reserve(surveys.size());
  for (const StationSurvey& s : surveys) {
    const double azimuth = !s.azimuth_defined                      ? std::numeric_limits<double>::quiet_NaN()
                           : w.north == NorthReference::grid_north ? s.azimuth_grid_deg
                                                                   : s.azimuth_true_deg;
    stations.push_back({s.md_m * per_metre, s.inclination_deg, azimuth});
  }
  std::vector<std::optional<WellpathPoint>> out(surveys.size());
  compute_wellpath(w.tie_in, w.vs_azimuth_deg, dls_course_length(w.units), stations, out);
  return out;
}

void write_surveys_csv(std::ostream& out, const std::vector<StationSurvey>& surveys, const WellpathSettings& w) {
  const std::string u = unit_suffix(w.units);
  out << "id,utc,utc_ns,trigger,md_m,frames,gx_g,gy_g,gz_g,hx_nt,hy_nt,hz_nt,inclination_deg,azimuth_defined,"
         "azimuth_raw_deg,azimuth_vector_deg,azimuth_compensated_deg,azimuth_true_deg,azimuth_grid_deg,"
         "toolface_deg,toolface_kind,total_gravity_g,total_field_nt,dip_deg,qc_pass,qc_gravity_error_g,"
         "qc_field_error_nt,qc_dip_error_deg,qc_failed,model,fit_id,"
      << "tvd_" << u << ",north_" << u << ",east_" << u << ",vs_" << u << ",dls_deg_per_"
      << (w.units == LengthUnit::foot ? "100ft" : "30m") << '\n';
  const std::vector<std::optional<WellpathPoint>> path = survey_wellpath(surveys, w);
  const auto fixed = format_fixed;
  for (std::size_t i = 0; i < surveys.size(); ++i) {
    const StationSurvey& s = surveys[i];
    auto err_cell = [&](const QcCheck& c, int decimals) {
      return c.checked ? fixed(c.error(), decimals) : std::string();
    };
    std::string failed;
    auto add_failed = [&](const QcCheck& c, const char* name) {
      if (c.checked && !c.pass) failed += (failed.empty() ? "" : " ") + std::string(name);
    };
    add_failed(s.qc.gravity, "gravity");
    add_failed(s.qc.field, "field");
    add_failed(s.qc.dip, "dip");
    out << s.id << ',' << text::utc_time_text(s.utc_ns, text::UtcForm::iso_milli) << ',' << s.utc_ns << ','
        << to_string(s.trigger) << ',' << fixed(s.md_m, 3) << ',' << s.frames << ',' << fixed(s.g.x(), 6) << ','
        << fixed(s.g.y(), 6) << ',' << fixed(s.g.z(), 6) << ',' << fixed(s.h.x(), 2) << ',' << fixed(s.h.y(), 2) << ','
        << fixed(s.h.z(), 2) << ',' << fixed(s.inclination_deg, 4) << ',' << (s.azimuth_defined ? 1 : 0) << ','
        << fixed(s.azimuth_raw_deg, 4) << ',' << fixed(s.azimuth_vector_deg, 4) << ','
        << fixed(s.azimuth_compensated_deg, 4) << ',' << fixed(s.azimuth_true_deg, 4) << ','
        << fixed(s.azimuth_grid_deg, 4) << ',' << fixed(s.toolface_deg, 4) << ',' << to_string(s.toolface_kind) << ','
        << fixed(s.total_gravity, 6) << ',' << fixed(s.total_field, 2) << ',' << fixed(s.dip_deg, 4) << ','
        << (s.qc.pass() ? 1 : 0) << ',' << err_cell(s.qc.gravity, 6) << ',' << err_cell(s.qc.field, 2) << ','
        << err_cell(s.qc.dip, 4) << ',' << failed << ',' << to_string(s.model) << ',' << s.fit_id;
    if (const std::optional<WellpathPoint>& p = path[i]) {
      out << ',' << fixed(p->tvd, 2) << ',' << fixed(p->north, 2) << ',' << fixed(p->east, 2) << ','
          << fixed(p->vertical_section, 2) << ',' << fixed(p->dls_deg_per_course, 2) << '\n';
    } else {
      out << ",,,,,\n";
    }
  }
}

}  // namespace mwd::survey_log
