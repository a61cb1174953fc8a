#include "tools/mwdctl/calibrate_tool_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string_view>

#include "core/angles.hpp"
#include "core/normal_gravity.hpp"
#include "core/survey.hpp"
#include "core/tumble_fit.hpp"
#include "daemon/base/atomic_file.hpp"
#include "daemon/base/calibration_file.hpp"
#include "daemon/base/config_reader.hpp"
#include "daemon/base/small_file.hpp"
#include "text/utc_time.hpp"
#include "tools/cli/cli_args.hpp"

namespace mwd::tools {

namespace {

constexpr const char* kRawColumns[6] = {"gx", "gy", "gz", "hx", "hy", "hz"};

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string where(const CsvTable& t, std::size_t row) { return t.source() + ":" + std::to_string(t.line_of(row)); }

bool same_attitude(const Attitude& a, const Attitude& b) {
  constexpr double kTol = 0.01;  // degrees: a stand repeats its positions far better
  return std::abs(a.inclination_deg - b.inclination_deg) < kTol &&
         std::abs(angle_diff(a.azimuth_deg, b.azimuth_deg)) < kTol &&
         std::abs(angle_diff(a.toolface_deg, b.toolface_deg)) < kTol;
}

std::string lines_text(const std::vector<std::size_t>& lines) {
  std::string s;
  for (std::size_t i = 0; i < lines.size(); ++i) s += (i ? ", " : "") + std::to_string(lines[i]);
  return s;
}

// Temperatures within kSameTemperatureC of the first of a group are one
// temperature; returns the groups' means, ascending.
std::vector<double> distinct_temperatures(const std::vector<StandRow>& rows) {
  std::vector<double> temps;
  temps.reserve(rows.size());
  for (const StandRow& r : rows) temps.push_back(r.position.temp_c);
  std::sort(temps.begin(), temps.end());
  std::vector<double> means;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= temps.size(); ++i) {
    if (i == temps.size() || temps[i] - temps[start] > kSameTemperatureC) {
      double sum = 0.0;
      for (std::size_t j = start; j < i; ++j) sum += temps[j];
      means.push_back(sum / static_cast<double>(i - start));
      start = i;
    }
  }
  return means;
}

std::string now_utc() {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::string t = text::utc_time_text((ns / 1'000'000'000) * 1'000'000'000, text::UtcForm::iso_milli);
  return t.substr(0, 19) + "Z";  // whole seconds
}

std::string date_after(const std::string& utc, int days) {
  const auto ns = text::parse_utc_time(utc);
  const std::int64_t later = *ns + static_cast<std::int64_t>(days) * 86'400'000'000'000;
  return text::utc_time_text(later, text::UtcForm::iso_milli).substr(0, 10);
}

double rms(const std::vector<PositionResidual>& r, double PositionResidual::*member) {
  double sum = 0.0;
  for (const PositionResidual& p : r) sum += p.*member * p.*member;
  return r.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(r.size()));
}

// The calibration file, replaced atomically: a crash mid-write leaves the old
// file or the new one, never half a calibration.
void write_calibration(const std::string& path, const ToolCalibration& cal) {
  std::string error;
  if (!daemon::write_file_atomically(path, daemon::calibration_file_text(cal), error))
    throw CalibrationError("cannot write " + path + ": " + error);
}

void print_triad(std::ostream& out, const char* name, const TriadEstimate& e, const char* unit) {
  out << "# " << name << ": rank " << e.rank << " of " << e.parameters << ", condition " << fmt("%.3g", e.condition)
      << ", residual RMS " << fmt("%.3g", e.residual_rms) << ' ' << unit << ", " << e.iterations << " iterations\n";
  for (int k = 0; k <= e.triad.order; ++k) {
    const auto i = static_cast<std::size_t>(k);
    for (int a = 0; a < 3; ++a)
      out << name << ".b" << k << "."
          << "xyz"[a] << ',' << fmt("%.9g", e.triad.bias[i](a)) << ',' << fmt("%.3g", e.bias_sigma[i](a)) << '\n';
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        out << name << ".k" << k << "_"
            << "xyz"[a] << "." << c << ',' << fmt("%.9g", e.triad.matrix[i](a, c)) << ','
            << fmt("%.3g", e.matrix_sigma[i](a, c)) << '\n';
  }
}

}  // namespace

std::vector<StandRow> read_stand_rows(const CsvTable& table, const StandOptions& options,
                                      std::vector<std::string>& notes) {
  for (const std::string_view c : {"inc_deg", "azi_deg", "tf_deg", "temp_c", "gx", "gy", "gz", "hx", "hy", "hz"})
    if (const bool attitude = c == "inc_deg" || c == "azi_deg" || c == "tf_deg";
        !table.has_column(c) && !(options.tumble && attitude))
      throw CsvError(table.source() + ": no column '" + std::string(c) + "' (" +
                     (options.tumble ? "a tumble needs temp_c, gx, gy, gz, hx, hy, hz"
                                     : "the stand CSV needs inc_deg, azi_deg, tf_deg, temp_c, gx, gy, gz, hx, hy, hz") +
                     ")");
  std::vector<StandRow> rows;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    StandRow row;
    row.lines.push_back(table.line_of(r));
    StandPosition& p = row.position;
    p.temp_c = table.number(r, "temp_c");
    // What a calibration file can hold ([temperature], docs/calibration.md).
    if (!(p.temp_c >= -60.0 && p.temp_c <= 250.0))
      throw CalibrationError(where(table, r) + ": temp_c = " + fmt("%g", p.temp_c) +
                             " degC is outside what a calibration file can hold (-60 to 250 degC)");
    if (!options.tumble) {
      p.attitude.inclination_deg = table.number(r, "inc_deg");
      const double azi = table.number(r, "azi_deg");
      p.attitude.azimuth_deg = wrap_360(options.declination_deg ? azi - *options.declination_deg : azi);
      p.attitude.toolface_deg = wrap_360(table.number(r, "tf_deg"));
      if (p.attitude.inclination_deg < 0.0 || p.attitude.inclination_deg > 180.0)
        throw CalibrationError(where(table, r) + ": inc_deg must be between 0 and 180");
    }
    double raw[6];
    for (int i = 0; i < 6; ++i) {
      raw[i] = table.number(r, kRawColumns[i]);
      if (std::abs(raw[i]) >= kSaturationCounts)
        throw CalibrationError(where(table, r) + ": " + kRawColumns[i] + " = " + fmt("%g", raw[i]) +
                               " is at the sensor's saturation (|counts| >= 32767): the position cannot be used");
    }
    p.g_raw = Eigen::Vector3d(raw[0], raw[1], raw[2]);
    p.h_raw = Eigen::Vector3d(raw[3], raw[4], raw[5]);
    if (options.tumble) {  // no attitude to call two readings the same
      rows.push_back(row);
      continue;
    }
    // The same attitude at the same temperature is a repeat: averaged.
    auto same = std::find_if(rows.begin(), rows.end(), [&](const StandRow& o) {
      return same_attitude(o.position.attitude, p.attitude) &&
             std::abs(o.position.temp_c - p.temp_c) <= kSameTemperatureC;
    });
    if (same == rows.end()) {
      rows.push_back(row);
      continue;
    }
    const auto n = static_cast<double>(same->lines.size());
    same->position.g_raw = (same->position.g_raw * n + p.g_raw) / (n + 1.0);
    same->position.h_raw = (same->position.h_raw * n + p.h_raw) / (n + 1.0);
    same->position.temp_c = (same->position.temp_c * n + p.temp_c) / (n + 1.0);
    same->lines.push_back(table.line_of(r));
  }
  for (const StandRow& r : rows)
    if (r.lines.size() > 1)
      notes.push_back("lines " + lines_text(r.lines) + " are the same attitude at the same temperature: averaged");
  return rows;
}

StandResult run_stand_calibration(const CsvTable& table, const StandOptions& options) {
  StandResult res;
  res.rows = read_stand_rows(table, options, res.notes);
  if (res.rows.empty()) throw CalibrationError(table.source() + ": no positions");
  res.temperatures = distinct_temperatures(res.rows);
  for (const double t : res.temperatures) {
    std::vector<std::size_t> lines;
    for (const StandRow& r : res.rows)
      if (std::abs(r.position.temp_c - t) <= kSameTemperatureC) lines.push_back(r.lines.front());
    if (static_cast<int>(lines.size()) < kMinPositionsPerTemperature)
      throw CalibrationError(table.source() + ": only " + std::to_string(lines.size()) + " positions at " +
                             fmt("%.1f", t) + " degC (lines " + lines_text(lines) + "): at least " +
                             std::to_string(kMinPositionsPerTemperature) + " per temperature, spread over the sphere");
  }
  const int distinct = static_cast<int>(res.temperatures.size());
  res.order = options.order.value_or(std::min(1, distinct - 1));
  if (res.order > distinct - 1)
    throw CalibrationError("--order " + std::to_string(res.order) + " needs " + std::to_string(res.order + 1) +
                           " distinct temperatures; the run has " + std::to_string(distinct));
  double t0 = 0.0;
  for (const double t : res.temperatures) t0 += t;
  t0 = options.reference_temp_c.value_or(std::round(t0 / distinct * 10.0) / 10.0);

  if (options.tumble) {
    std::vector<TumbleReading> readings;
    for (const StandRow& r : res.rows) readings.push_back({r.position.temp_c, r.position.g_raw, r.position.h_raw});
    res.fit = fit_tumble(readings, options.reference, t0, res.order);
  } else {
    std::vector<StandPosition> positions;
    for (const StandRow& r : res.rows) positions.push_back(r.position);
    res.fit = fit_stand(positions, options.reference, t0, res.order);
  }
  if (!res.fit.ok) throw CalibrationError(table.source() + ": " + res.fit.reason);

  ToolCalibration& cal = res.calibration;
  cal.serial = options.serial;
  cal.made_utc = options.made_utc.empty() ? now_utc() : options.made_utc;
  cal.valid_until = options.valid_until.empty() ? date_after(cal.made_utc, 180) : options.valid_until;
  cal.made_by = std::string(options.tumble ? "mwdctl calibrate-tool --tumble: " : "mwdctl calibrate-tool: stand run ") +
                table.source() + " (" + std::to_string(res.rows.size()) +
                (options.tumble ? " readings at " : " positions at ") + std::to_string(distinct) +
                " temperatures, order " + std::to_string(res.order) +
                (options.tumble ? "; magnitude and dip only: no tilt of the block in the housing, no toolface zero, "
                                  "no drift of the misalignment)"
                                : ")");
  cal.reference_temp_c = t0;
  // The range, widened by the grouping tolerance, within what a file can hold.
  cal.temp_min_c = std::max(-60.0, res.temperatures.front() - kSameTemperatureC);
  cal.temp_max_c = std::min(250.0, res.temperatures.back() + kSameTemperatureC);
  cal.accelerometer = res.fit.accelerometer.triad;
  cal.magnetometer = res.fit.magnetometer.triad;
  cal.residual_gravity_g = rms(res.fit.residuals, &PositionResidual::gravity_g);
  cal.residual_field_nt = rms(res.fit.residuals, &PositionResidual::field_nt);
  cal.residual_dip_deg = rms(res.fit.residuals, &PositionResidual::dip_deg);
  cal.id = daemon::calibration_id(cal);
  if (const auto p = cal.check()) throw CalibrationError("the fitted calibration is not sound: " + to_string(*p));
  return res;
}

ToolCalibration import_forward_calibration(const std::string& text, const std::string& name, std::optional<int> order,
                                           double& max_error) {
  daemon::ConfigReader r = daemon::ConfigReader::from_string(text, name);
  const auto require = [&r](std::string_view table, std::string_view key) {
    if (!r.has(table, key)) r.fail(table, key, "missing");
  };
  for (const char* key : {"serial", "axes", "reference_c", "min_c", "max_c", "valid_until", "made", "source"})
    require("tool", key);
  ToolCalibration cal;
  cal.serial = r.string("tool", "serial", "");
  if (const std::string why = daemon::calibration_serial_problem(cal.serial); !why.empty())
    r.fail("tool", "serial", why);
  const std::string axes = r.string("tool", "axes", "");
  if (axes != "tool" && axes != "iscwsa") r.fail("tool", "axes", "must be \"tool\" or \"iscwsa\"");
  cal.reference_temp_c = r.number("tool", "reference_c", 25.0, -60.0, 250.0);
  cal.temp_min_c = r.number("tool", "min_c", 25.0, -60.0, 250.0);
  cal.temp_max_c = r.number("tool", "max_c", 25.0, -60.0, 250.0);
  if (!(cal.temp_min_c < cal.temp_max_c))
    r.fail("tool", "max_c", "the valid range is empty: max_c must be above min_c");
  cal.valid_until = r.string("tool", "valid_until", "");
  if (!daemon::is_calibration_date(cal.valid_until)) r.fail("tool", "valid_until", "must be a date such as 2027-06-30");
  cal.made_utc = r.string("tool", "made", "");
  if (!text::parse_utc_time(cal.made_utc)) r.fail("tool", "made", "must be a UTC time such as 2026-12-17T10:00:00Z");
  const std::string source = r.string("tool", "source", "");
  const auto triad = [&](const char* table, TriadCalibration& out) {
    ForwardTriad f;
    require(table, "order");
    f.order = static_cast<int>(r.integer(table, "order", 0, 0, kMaxCalibrationOrder));
    for (int k = 0; k <= f.order; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const std::string c = "c" + std::to_string(k);
      require(table, c);
      const auto cv = r.vector3(table, c, {0, 0, 0});
      f.offset[i] = Eigen::Vector3d(cv[0], cv[1], cv[2]);
      for (int row = 0; row < 3; ++row) {
        const std::string key = "a" + std::to_string(k) + "_" + "xyz"[row];
        require(table, key);
        const auto v = r.vector3(table, key, {0, 0, 0});
        f.matrix[i].row(row) = Eigen::Vector3d(v[0], v[1], v[2]).transpose();
      }
    }
    const auto inv = invert_forward(f, axes == "iscwsa" ? ForwardAxes::iscwsa : ForwardAxes::tool, cal.reference_temp_c,
                                    cal.temp_min_c, cal.temp_max_c, order.value_or(f.order));
    if (!inv) throw CalibrationError(name + ": [" + table + "]: A cannot be inverted somewhere in the valid range");
    out = inv->triad;
    max_error = std::max(max_error, inv->max_error);
  };
  max_error = 0.0;
  triad("accelerometer", cal.accelerometer);
  triad("magnetometer", cal.magnetometer);
  r.finish();
  cal.made_by =
      "mwdctl calibrate-tool import: " + (source.empty() ? name : source) + " (forward form, " + axes + " axes)";
  cal.id = daemon::calibration_id(cal);
  if (const auto p = cal.check())
    throw CalibrationError(name + ": the imported calibration is not sound: " + to_string(*p));
  return cal;
}

namespace {

void print_stand_result(std::ostream& out, const StandResult& res, const StandOptions& options) {
  out << "# mwdctl calibrate-tool: " << res.rows.size() << " positions at " << res.temperatures.size()
      << (res.temperatures.size() == 1 ? " temperature (" : " temperatures (");
  for (std::size_t i = 0; i < res.temperatures.size(); ++i) out << (i ? ", " : "") << fmt("%.1f", res.temperatures[i]);
  out << " degC), order " << res.order << ", reference " << fmt("%.1f", res.calibration.reference_temp_c)
      << " degC, gravity " << options.reference.gravity_g << " g, field " << options.reference.field.total << " nT dip "
      << options.reference.field.dip_deg << " deg\n";
  for (const std::string& n : res.notes) out << "# note: " << n << '\n';
  if (options.tumble)
    out << "# a tumble: magnitude and dip only, the accelerometer's K0 symmetric (docs/calibration.md)\n";
  out << "position,line,inc_deg,azi_deg,tf_deg,temp_c,gravity_residual_g,field_residual_nt,dip_residual_deg\n";
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const StandPosition& p = res.rows[i].position;
    const PositionResidual& r = res.fit.residuals[i];
    out << i + 1 << ',' << res.rows[i].lines.front() << ',';
    if (options.tumble)
      out << ",,,";  // no known attitude
    else
      out << fmt("%.3f", p.attitude.inclination_deg) << ',' << fmt("%.3f", p.attitude.azimuth_deg) << ','
          << fmt("%.3f", p.attitude.toolface_deg) << ',';
    out << fmt("%.2f", p.temp_c) << ',' << fmt("%.6f", r.gravity_g) << ',' << fmt("%.2f", r.field_nt) << ','
        << fmt("%.4f", r.dip_deg) << '\n';
  }
  out << "parameter,value,sigma\n";
  print_triad(out, "accelerometer", res.fit.accelerometer, "g");
  print_triad(out, "magnetometer", res.fit.magnetometer, "nT");
  out << "# RMS residuals: gravity " << fmt("%.3g", res.calibration.residual_gravity_g) << " g, field "
      << fmt("%.3g", res.calibration.residual_field_nt) << " nT, dip " << fmt("%.3g", res.calibration.residual_dip_deg)
      << " deg\n";
}

// The first positions beyond the acceptance limits, or empty.
std::string acceptance_failures(const StandResult& res, const StandOptions& o) {
  std::string out;
  int n = 0;
  for (std::size_t i = 0; i < res.rows.size(); ++i) {
    const PositionResidual& r = res.fit.residuals[i];
    std::string why;
    if (std::abs(r.gravity_g) > o.max_gravity_residual_g) why += " gravity " + fmt("%.4f", r.gravity_g) + " g";
    if (std::abs(r.field_nt) > o.max_field_residual_nt) why += " field " + fmt("%.1f", r.field_nt) + " nT";
    if (std::abs(r.dip_deg) > o.max_dip_residual_deg) why += " dip " + fmt("%.3f", r.dip_deg) + " deg";
    if (why.empty()) continue;
    if (n++ < 5) out += "\n  line " + std::to_string(res.rows[i].lines.front()) + ":" + why;
  }
  if (n > 5) out += "\n  ... and " + std::to_string(n - 5) + " more";
  return n ? std::to_string(n) + " positions beyond the acceptance limits (gravity " +
                 fmt("%g", o.max_gravity_residual_g) + " g, field " + fmt("%g", o.max_field_residual_nt) + " nT, dip " +
                 fmt("%g", o.max_dip_residual_deg) + " deg):" + out
           : "";
}

std::pair<double, double> pair_option(ArgCursor& args, std::string_view option) {
  const std::string v(args.value(option));
  const auto comma = v.find(',');
  char* end = nullptr;
  const double a = std::strtod(v.c_str(), &end);
  if (comma == std::string::npos || end != v.c_str() + comma)
    throw UsageError(std::string(option) + " takes TOTAL_NT,DIP_DEG, got '" + v + "'");
  const double b = std::strtod(v.c_str() + comma + 1, &end);
  if (*end != '\0' || !std::isfinite(a) || !std::isfinite(b) || a <= 0.0 || std::abs(b) > 90.0)
    throw UsageError(std::string(option) + " takes TOTAL_NT,DIP_DEG (total above 0, dip within 90), got '" + v + "'");
  return {a, b};
}

int apply_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage = "usage: mwdctl calibrate-tool apply CAL RAW.csv\n";
  if (argc == 1 && (std::string_view(argv[0]) == "-h" || std::string_view(argv[0]) == "--help")) {
    out << kUsage;
    return 0;
  }
  if (argc != 2) {
    err << "mwdctl calibrate-tool apply: needs a calibration file and a CSV of raw readings\n" << kUsage;
    return 2;
  }
  try {
    const ToolCalibration cal = daemon::read_calibration_file(argv[0]);
    const CsvTable table = CsvTable::read_file(argv[1]);
    for (const char* c : {"temp_c", "gx", "gy", "gz", "hx", "hy", "hz"})
      if (!table.has_column(c))
        throw CsvError(table.source() + ": no column '" + c + "' (RAW.csv needs temp_c, gx, gy, gz, hx, hy, hz)");
    out << "# calibration " << cal.id << " (tool " << cal.serial << ", valid " << fmt("%g", cal.temp_min_c) << " to "
        << fmt("%g", cal.temp_max_c) << " degC until " << cal.valid_until << "); azimuth magnetic\n";
    out << "gx,gy,gz,hx,hy,hz,inclination_deg,azimuth_deg,toolface_deg,flags\n";
    std::size_t outside = 0;
    for (std::size_t r = 0; r < table.rows(); ++r) {
      // An empty temp_c is a frame without a temperature: the reference
      // temperature, as mwdd uses then (mwdctl replay --output frames writes it so).
      const bool no_temperature = table.text(r, "temp_c").empty();
      const double t = no_temperature ? cal.reference_temp_c : table.number(r, "temp_c");
      const Eigen::Vector3d g =
          cal.gravity(Eigen::Vector3d(table.number(r, "gx"), table.number(r, "gy"), table.number(r, "gz")), t);
      const Eigen::Vector3d h =
          cal.field(Eigen::Vector3d(table.number(r, "hx"), table.number(r, "hy"), table.number(r, "hz")), t);
      const Survey s = compute_survey(g, h);
      std::string flags = no_temperature ? "no_temperature" : "";
      if (!no_temperature && !cal.in_range(t)) {
        flags = "temperature_out_of_range";
        ++outside;
      }
      if (!s.ok()) flags += std::string(flags.empty() ? "" : "|") + to_string(s.status);
      if (s.ok() && !s.azimuth_defined) flags += std::string(flags.empty() ? "" : "|") + "azimuth_undefined";
      out << fmt("%.7f", g.x()) << ',' << fmt("%.7f", g.y()) << ',' << fmt("%.7f", g.z()) << ',' << fmt("%.2f", h.x())
          << ',' << fmt("%.2f", h.y()) << ',' << fmt("%.2f", h.z()) << ',' << fmt("%.4f", s.inclination_deg) << ','
          << (s.azimuth_defined ? fmt("%.4f", s.azimuth_deg) : "") << ',' << fmt("%.4f", s.toolface_deg) << ','
          << (flags.empty() ? "ok" : flags) << '\n';
    }
    if (outside)
      err << "mwdctl calibrate-tool apply: warning: " << outside
          << " rows outside the calibration's temperature range (" << fmt("%g", cal.temp_min_c) << " to "
          << fmt("%g", cal.temp_max_c) << " degC), flagged\n";
    return 0;
  } catch (const daemon::ConfigError& e) {
    err << "mwdctl calibrate-tool apply: " << e.what() << '\n';
    return 3;
  } catch (const CsvError& e) {
    err << "mwdctl calibrate-tool apply: " << e.what() << '\n';
    return 3;
  }
}

int import_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage = "usage: mwdctl calibrate-tool import VENDOR.toml -o FILE [--order N]\n";
  std::string path, output;
  std::optional<int> order;
  try {
    ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "-o" || a == "--output")
        output = std::string(args.value(a));
      else if (a == "--order")
        order = args.integer(a, 0, kMaxCalibrationOrder);
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else if (!a.empty() && a.front() == '-')
        throw UsageError("unknown option '" + std::string(a) + "'");
      else if (path.empty())
        path = a;
      else
        throw UsageError("more than one vendor file given");
    }
    if (path.empty()) throw UsageError("no vendor file given");
    if (output.empty()) throw UsageError("-o FILE is required");
  } catch (const UsageError& e) {
    err << "mwdctl calibrate-tool import: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    daemon::SmallFileOptions small;
    small.max_bytes = 256 * 1024;  // a vendor's sheet is a few kilobytes
    small.regular_only = true;
    const daemon::SmallFile vendor = daemon::read_small_file(path, small);
    if (!vendor.ok()) throw daemon::ConfigError(vendor.error);
    double max_error = 0.0;
    const ToolCalibration cal = import_forward_calibration(vendor.bytes, path, order, max_error);
    write_calibration(output, cal);
    out << "# imported " << path << ": K = A^-1 fitted with order " << cal.accelerometer.order << "/"
        << cal.magnetometer.order << " over " << cal.temp_min_c << ".." << cal.temp_max_c << " degC, largest |K*A - I| "
        << fmt("%.3g", max_error) << "\n# wrote " << output << " (calibration " << cal.id << ")\n";
    return 0;
  } catch (const daemon::ConfigError& e) {
    err << "mwdctl calibrate-tool import: " << e.what() << '\n';
    return 3;
  } catch (const CalibrationError& e) {
    err << "mwdctl calibrate-tool import: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace

int calibrate_tool_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  static constexpr const char* kUsage =
      "usage: mwdctl calibrate-tool STAND.csv --reference-field TOTAL_NT,DIP_DEG --serial SERIAL -o FILE\n"
      "                             [--declination DEG] [--gravity G | --latitude DEG [--height M]]\n"
      "                             [--order N] [--reference-temp C]\n"
      "                             [--valid-until YYYY-MM-DD] [--max-gravity-residual G]\n"
      "                             [--max-field-residual NT] [--max-dip-residual DEG]\n"
      "       mwdctl calibrate-tool TUMBLE.csv --tumble --reference-field TOTAL_NT,DIP_DEG --serial SERIAL -o FILE "
      "...\n"
      "       mwdctl calibrate-tool apply CAL RAW.csv\n"
      "       mwdctl calibrate-tool import VENDOR.toml -o FILE [--order N]\n"
      "STAND.csv: a header and one row per position: inc_deg, azi_deg (magnetic unless --declination),\n"
      "tf_deg (gravity toolface), temp_c, and the raw counts gx, gy, gz, hx, hy, hz (docs/calibration.md)\n"
      "--tumble: no known attitudes (temp_c and the counts only): magnitude and dip constraints; it cannot\n"
      "give the block's tilt in the housing, the toolface zero or a misalignment that drifts (docs/calibration.md)\n";
  if (argc >= 1 && std::string_view(argv[0]) == "apply") return apply_main(argc - 1, argv + 1, out, err);
  if (argc >= 1 && std::string_view(argv[0]) == "import") return import_main(argc - 1, argv + 1, out, err);
  StandOptions opt;
  std::optional<double> latitude;
  double height_m = 0.0;
  bool gravity_given = false;
  try {
    ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string_view a = args.next();
      if (a == "--reference-field") {
        const auto [total, dip] = pair_option(args, a);
        opt.reference.field = {total, dip};
        opt.have_reference = true;
      } else if (a == "--declination")
        opt.declination_deg = args.number(a);
      else if (a == "--gravity") {
        gravity_given = true;
        opt.reference.gravity_g = args.number(a);
        if (!(opt.reference.gravity_g > 0.9 && opt.reference.gravity_g < 1.1))
          throw UsageError("--gravity is the stand's local gravity in g, near 1");
      } else if (a == "--latitude") {
        latitude = args.number(a);
        if (std::abs(*latitude) > 90.0) throw UsageError("--latitude must be between -90 and 90 degrees");
      } else if (a == "--height")
        height_m = args.number(a);
      else if (a == "--order")
        opt.order = args.integer(a, 0, kMaxCalibrationOrder);
      else if (a == "--reference-temp")
        opt.reference_temp_c = args.number(a);
      else if (a == "--serial")
        opt.serial = std::string(args.value(a));
      else if (a == "--valid-until")
        opt.valid_until = std::string(args.value(a));
      else if (a == "--max-gravity-residual")
        opt.max_gravity_residual_g = args.number(a);
      else if (a == "--max-field-residual")
        opt.max_field_residual_nt = args.number(a);
      else if (a == "--max-dip-residual")
        opt.max_dip_residual_deg = args.number(a);
      else if (a == "-o" || a == "--output")
        opt.output = std::string(args.value(a));
      else if (a == "--tumble")
        opt.tumble = true;
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else if (!a.empty() && a.front() == '-')
        throw UsageError("unknown option '" + std::string(a) + "'");
      else if (opt.path.empty())
        opt.path = a;
      else
        throw UsageError("more than one stand file given");
    }
    if (latitude) {
      if (gravity_given) throw UsageError("give --gravity or --latitude (and --height), not both");
      // The stand's local gravity from the WGS 84 normal gravity formula.
      opt.reference.gravity_g = normal_gravity_g(*latitude, height_m);
    } else if (height_m != 0.0) {
      throw UsageError("--height needs --latitude");
    }
    if (opt.path.empty()) throw UsageError("no stand file given");
    if (opt.tumble && opt.declination_deg) throw UsageError("--declination means nothing to a tumble: no azimuths");
    if (!opt.have_reference) throw UsageError("--reference-field TOTAL_NT,DIP_DEG is required (the stand's field)");
    if (opt.serial.empty()) throw UsageError("--serial is required (the tool's serial number goes in the file)");
    if (const std::string why = daemon::calibration_serial_problem(opt.serial); !why.empty())
      throw UsageError("--serial " + why);
    if (opt.output.empty()) throw UsageError("-o FILE is required (where the calibration file is written)");
    if (!opt.valid_until.empty() && !daemon::is_calibration_date(opt.valid_until))
      throw UsageError("--valid-until must be a date such as 2027-06-30");
  } catch (const UsageError& e) {
    err << "mwdctl calibrate-tool: " << e.what() << '\n' << kUsage;
    return 2;
  }
  try {
    const CsvTable table = CsvTable::read_file(opt.path);
    const StandResult res = run_stand_calibration(table, opt);
    print_stand_result(out, res, opt);
    if (const std::string failed = acceptance_failures(res, opt); !failed.empty())
      throw CalibrationError(failed + "\nno calibration written");
    write_calibration(opt.output, res.calibration);
    out << "# wrote " << opt.output << " (calibration " << res.calibration.id << ")\n";
    return 0;
  } catch (const CsvError& e) {
    err << "mwdctl calibrate-tool: " << e.what() << '\n';
    return 3;
  } catch (const CalibrationError& e) {
    err << "mwdctl calibrate-tool: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace mwd::tools
