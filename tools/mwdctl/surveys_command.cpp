#include "tools/mwdctl/surveys_command.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <utility>

#include "daemon/base/small_file.hpp"
#include "survey_log/survey_listing.hpp"
#include "survey_log/survey_log.hpp"
#include "survey_log/survey_log_reader.hpp"
#include "survey_log/survey_record.hpp"
#include "text/utc_time.hpp"
#include "tools/cli/cli_args.hpp"
#include "tools/mwdctl/wellpath_options.hpp"

namespace mwd::tools {

namespace {

constexpr const char* kUsage =
    "usage: mwdctl surveys [--state-dir DIR] [--file PATH] [--csv]\n"
    "                      [--wellpath FILE] [--tie-in MD,TVD,NORTH,EAST[,INC,AZI]]\n"
    "                      [--vs-azimuth DEG] [--units m|ft] [--north true|grid]\n"
    "  lists the station surveys mwdd has logged, oldest first. The log is\n"
    "  DIR/surveys.jsonl (DIR default /var/lib/mwdd, the [state] directory of\n"
    "  mwdd.toml), or PATH. Read only: a torn last record or corrupt lines are\n"
    "  reported on stderr and the rest are listed. The table is preceded on\n"
    "  stderr by the log's id (a survey is log id and survey id; 'unknown' for a\n"
    "  log of format version 1, which mwdd upgrades when it opens it, or a log\n"
    "  whose header is damaged); --csv does not print it.\n"
    "  Table: survey id, UTC time, MD, inclination, the azimuths (raw, vector-\n"
    "  corrected, compensated: magnetic; then true and grid), the wellpath (TVD,\n"
    "  north, east, vertical section, DLS), toolface with its kind (G gravity,\n"
    "  M magnetic), |g|, |B|, dip, QC (ok, '-' when nothing could be checked,\n"
    "  or the failing checks with their error) and the model.\n"
    "  Wellpath: minimum curvature from the tie-in (default: MD 0, at the origin,\n"
    "  vertical), the surveys in MD order with the true (or grid) azimuth. Not on\n"
    "  the path ('-', empty in CSV): no MD, at or above the tie-in MD, an MD\n"
    "  logged again later (the later survey is used), an undefined azimuth\n"
    "  unless the inclination is below 1e-6 deg.\n"
    "  --tie-in MD,TVD,NORTH,EAST[,INC,AZI]: the tie-in point in the --units\n"
    "    (lengths within +-1e6; INC 0..180 and AZI 0..360 deg, default 0).\n"
    "  --vs-azimuth DEG: the vertical section's azimuth (0..360, default 0).\n"
    "  --units m|ft: wellpath lengths in metres, DLS per 30 m (default), or in\n"
    "    feet, DLS per 100 ft (MD is converted; the log's md_m stays metres).\n"
    "  --north true|grid: the azimuth used (default true).\n"
    "  --wellpath FILE: the [wellpath] table of a TOML file (mwd-web's\n"
    "    configuration; its other tables are ignored): tie_in_md, tie_in_tvd,\n"
    "    tie_in_north, tie_in_east, tie_in_inclination_deg, tie_in_azimuth_deg,\n"
    "    vs_azimuth_deg, units (\"m\"|\"ft\"), north (\"true\"|\"grid\"), all\n"
    "    optional; an unknown key is refused. The tie-in is in the file's units.\n"
    "    The options above override the file.\n"
    "  --csv: a header line, then one row per survey; angles in degrees, fields\n"
    "  in nT, gravity in g; an empty cell is unknown (NaN) or not checked:\n"
    "    id,utc (ISO-8601 ms),utc_ns,trigger (still|command),md_m,frames,\n"
    "    gx_g,gy_g,gz_g,hx_nt,hy_nt,hz_nt,inclination_deg,azimuth_defined (1|0),\n"
    "    azimuth_raw_deg,azimuth_vector_deg,azimuth_compensated_deg,\n"
    "    azimuth_true_deg,azimuth_grid_deg,toolface_deg,toolface_kind (gravity|magnetic),\n"
    "    total_gravity_g,total_field_nt,dip_deg,qc_pass (1|0),qc_gravity_error_g,\n"
    "    qc_field_error_nt,qc_dip_error_deg,qc_failed (failing checks: gravity field dip,\n"
    "    space-separated),model (none|polynomial|vector|vector+polynomial),fit_id,\n"
    "    tvd_m,north_m,east_m,vs_m,dls_deg_per_30m (with --units ft: tvd_ft,\n"
    "    north_ft,east_ft,vs_ft,dls_deg_per_100ft; 2 decimals, empty off the path)\n"
    "  Exit 0 listed (also an empty or missing log), 2 usage or a bad --wellpath\n"
    "  file, 3 the log cannot be read or the state directory does not exist.\n";

struct Options {
  std::string path;
  bool csv = false;
  WellpathOptions wellpath;
};

std::string cell(double v, int decimals) {
  std::string s = survey_log::format_fixed(v, decimals);
  return s.empty() ? "-" : s;
}

std::string signed_error(double v, int decimals, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.*f%s", decimals, v, unit);
  return buf;
}

enum class ReadStatus { ok, missing, failed };

// The survey log is read whole; far more than a well's surveys would ever fill.
constexpr std::size_t kMaxSurveyLogBytes = std::size_t{1} << 30;

ReadStatus read_log_file(const std::string& path, std::string& bytes, std::string& error) {
  daemon::SmallFileOptions o;
  o.max_bytes = kMaxSurveyLogBytes;
  daemon::SmallFile file = daemon::read_small_file(path, o);
  if (file.status == daemon::SmallFileStatus::missing) return ReadStatus::missing;
  if (!file.ok()) {
    error = std::move(file.error);
    return ReadStatus::failed;
  }
  bytes = std::move(file.bytes);
  return ReadStatus::ok;
}

std::string log_id_text(const survey_log::SurveyLogReport& r) {
  switch (r.header) {
    case survey_log::SurveyLogHeaderState::valid: return "log id " + r.log_id + " (created " + r.created_utc + ")";
    case survey_log::SurveyLogHeaderState::damaged: return "log id unknown (the log header is damaged)";
    case survey_log::SurveyLogHeaderState::none: break;
  }
  return "log id unknown (format version 1, no header: mwdd adds one when it next opens the log)";
}

}  // namespace

std::string survey_qc_text(const StationSurvey& s) {
  const SurveyQc& qc = s.qc;
  if (!qc.gravity.checked && !qc.field.checked && !qc.dip.checked) return "-";
  if (qc.pass()) return "ok";
  std::string text;
  auto add = [&](const QcCheck& c, const char* name, int decimals, const char* unit) {
    if (!c.checked || c.pass) return;
    if (!text.empty()) text += ' ';
    text += name;
    text += ' ';
    text += signed_error(c.error(), decimals, unit);
  };
  add(qc.gravity, "G", 4, "g");
  add(qc.field, "B", 0, "nT");
  add(qc.dip, "Dip", 2, "deg");
  return text;
}

void print_surveys_table(std::ostream& out, const std::vector<StationSurvey>& surveys,
                         const survey_log::WellpathSettings* wellpath) {
  std::vector<std::optional<WellpathPoint>> path;
  std::string lengths, dls;  // the wellpath columns' headings and cells
  if (wellpath) {
    path = survey_log::survey_wellpath(surveys, *wellpath);
    const std::string u = survey_log::unit_suffix(wellpath->units);
    char h[128];
    std::snprintf(h, sizeof h, "  %9s  %8s  %8s  %8s  %9s", ("TVD (" + u + ")").c_str(), ("N (" + u + ")").c_str(),
                  ("E (" + u + ")").c_str(), ("VS (" + u + ")").c_str(),
                  wellpath->units == survey_log::LengthUnit::foot ? "DLS/100ft" : "DLS/30m");
    lengths = h;
  }
  char line[640];
  std::snprintf(line, sizeof line, "%6s  %-19s  %8s  %6s  %7s  %7s  %8s  %8s  %8s%s  %6s  %7s  %7s  %6s  %-20s  %s\n",
                "#", "UTC time", "MD (m)", "Inc", "Azi raw", "Azi vec", "Azi comp", "Azi true", "Azi grid",
                lengths.c_str(), "TF", "G (g)", "B (nT)", "Dip", "QC", "model");
  out << line;
  for (std::size_t i = 0; i < surveys.size(); ++i) {
    const StationSurvey& s = surveys[i];
    std::string utc = text::utc_time_text(s.utc_ns, text::UtcForm::spaced_seconds);
    utc.pop_back();  // the column's title says UTC: no 'Z'
    // Below the inclination where azimuth is defined the azimuths mean nothing.
    auto azi = [&](double v) { return s.azimuth_defined ? cell(v, 2) : std::string("-"); };
    std::string tf = cell(s.toolface_deg, 1);
    if (tf != "-") tf += s.toolface_kind == ToolfaceKind::gravity ? 'G' : 'M';
    std::string model = to_string(s.model);
    if (s.fit_id != 0) model += " (fit " + std::to_string(s.fit_id) + ")";
    std::string well;
    if (wellpath) {
      const std::optional<WellpathPoint>& p = path[i];
      auto c = [&](double WellpathPoint::*m) { return p ? cell((*p).*m, 2) : std::string("-"); };
      char w[160];
      std::snprintf(w, sizeof w, "  %9s  %8s  %8s  %8s  %9s", c(&WellpathPoint::tvd).c_str(),
                    c(&WellpathPoint::north).c_str(), c(&WellpathPoint::east).c_str(),
                    c(&WellpathPoint::vertical_section).c_str(), c(&WellpathPoint::dls_deg_per_course).c_str());
      well = w;
    }
    std::snprintf(line, sizeof line,
                  "%6llu  %-19s  %8s  %6s  %7s  %7s  %8s  %8s  %8s%s  %6s  %7s  %7s  %6s  %-20s  %s\n",
                  static_cast<unsigned long long>(s.id), utc.c_str(), cell(s.md_m, 2).c_str(),
                  cell(s.inclination_deg, 2).c_str(), azi(s.azimuth_raw_deg).c_str(), azi(s.azimuth_vector_deg).c_str(),
                  azi(s.azimuth_compensated_deg).c_str(), azi(s.azimuth_true_deg).c_str(),
                  azi(s.azimuth_grid_deg).c_str(), well.c_str(), tf.c_str(), cell(s.total_gravity, 4).c_str(),
                  cell(s.total_field, 0).c_str(), cell(s.dip_deg, 2).c_str(), survey_qc_text(s).c_str(), model.c_str());
    out << line;
  }
}

int surveys_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  Options opt;
  try {
    ArgCursor args(argc, argv);
    std::optional<std::string> dir, file;
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--state-dir")
        dir = std::string(args.value(a));
      else if (a == "--file")
        file = std::string(args.value(a));
      else if (a == "--csv")
        opt.csv = true;
      else if (parse_wellpath_option(a, args, opt.wellpath))
        continue;
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else
        throw UsageError("unknown argument '" + std::string(a) + "'");
    }
    if (dir && file) throw UsageError("give either --state-dir or --file, not both");
    if (file && file->empty()) throw UsageError("--file needs a path");
    if (file) {
      opt.path = *file;
    } else {
      std::string d = dir.value_or(kDefaultStateDirectory);
      if (d.empty()) throw UsageError("--state-dir needs a directory");
      // A missing log is an empty one; a missing directory is a typo or the wrong machine.
      struct stat st {};
      if (::stat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        err << "mwdctl surveys: " << d << " is not a directory (mwdd's [state] directory, default "
            << kDefaultStateDirectory << ")\n";
        return 3;
      }
      if (d.back() != '/') d += '/';
      opt.path = d + std::string(survey_log::kSurveyLogFileName);
    }
  } catch (const UsageError& e) {
    err << "mwdctl surveys: " << e.what() << '\n' << kUsage;
    return 2;
  }
  survey_log::WellpathSettings wellpath;
  try {
    wellpath = resolve_wellpath(opt.wellpath);
  } catch (const daemon::ConfigError& e) {
    err << "mwdctl surveys: --wellpath: " << e.what() << '\n';
    return 2;
  }

  std::string bytes, error;
  const ReadStatus status = read_log_file(opt.path, bytes, error);
  if (status == ReadStatus::failed) {
    err << "mwdctl surveys: " << error << '\n';
    return 3;
  }
  const survey_log::SurveyLogContents log = survey_log::read_survey_log(bytes);
  for (const std::string& w : log.report.warnings) err << "mwdctl surveys: warning: " << opt.path << ": " << w << '\n';
  if (log.report.corrupt_records > 0)
    err << "mwdctl surveys: warning: " << log.report.corrupt_records
        << " corrupt record(s) skipped; the file is left as it is\n";
  if (log.report.torn_tail_bytes > 0)
    err << "mwdctl surveys: warning: the last record is torn (" << log.report.torn_tail_bytes
        << " bytes, an interrupted write); left as it is, mwdd moves it aside when it next opens the log\n";
  if (status == ReadStatus::missing)
    err << "mwdctl surveys: no surveys (" << opt.path << " does not exist)\n";
  else if (log.surveys.empty())
    err << "mwdctl surveys: no surveys in " << opt.path << '\n';

  if (!opt.csv && status == ReadStatus::ok)
    err << "mwdctl surveys: " << opt.path << ": " << log_id_text(log.report) << '\n';
  if (opt.csv)
    survey_log::write_surveys_csv(out, log.surveys, wellpath);
  else if (!log.surveys.empty())
    print_surveys_table(out, log.surveys, &wellpath);
  return 0;
}

}  // namespace mwd::tools
