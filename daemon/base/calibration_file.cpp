#include "daemon/base/calibration_file.hpp"

#include <limits>

#include <cstdio>
#include <string>

#include "core/crc32.hpp"
#include "daemon/base/config_reader.hpp"
#include "daemon/base/small_file.hpp"
#include "text/json_number.hpp"
#include "text/utc_time.hpp"

namespace mwd::daemon {

namespace {

constexpr const char* kRowNames[3] = {"x", "y", "z"};

std::string bias_key(int k) { return "b" + std::to_string(k); }
std::string row_key(int k, int row) { return "k" + std::to_string(k) + "_" + kRowNames[row]; }

void require(const ConfigReader& r, std::string_view table, std::string_view key) {
  if (!r.has(table, key)) r.fail(table, key, "missing (every key of a calibration file is required)");
}

Eigen::Vector3d vector_of(ConfigReader& r, std::string_view table, const std::string& key) {
  require(r, table, key);
  const std::array<double, 3> v = r.vector3(table, key, {0.0, 0.0, 0.0});
  return {v[0], v[1], v[2]};
}

TriadCalibration read_triad(ConfigReader& r, std::string_view table) {
  TriadCalibration t;
  require(r, table, "order");
  t.order = static_cast<int>(r.integer(table, "order", 0, 0, kMaxCalibrationOrder));
  for (int k = 0; k <= t.order; ++k) {
    const auto i = static_cast<std::size_t>(k);
    t.bias[i] = vector_of(r, table, bias_key(k));
    for (int row = 0; row < 3; ++row) t.matrix[i].row(row) = vector_of(r, table, row_key(k, row)).transpose();
  }
  return t;
}

// Shortest text that reads back to the same double, always with a decimal
// point or an exponent, so a TOML float ("2" would be an integer).
std::string number_text(double v) {
  char buf[text::kJsonNumberMax];
  return std::string(buf, text::format_json_shortest(v, buf));
}

std::string vector_text(const Eigen::Vector3d& v) {
  return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + "]";
}

// A TOML basic string (the fields are ours or a person's: quotes, backslashes
// and control characters escaped).
std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string triad_text(const char* table, const TriadCalibration& t, const char* bias_unit, const char* k_unit) {
  std::string out = std::string("\n[") + table + "]\norder = " + std::to_string(t.order) + "\n";
  for (int k = 0; k <= t.order; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const std::string per = k == 0 ? "" : k == 1 ? " per degC" : " per degC^" + std::to_string(k);
    out += bias_key(k) + " = " + vector_text(t.bias[i]) + "  # " + bias_unit + per + "\n";
    for (int row = 0; row < 3; ++row)
      out += row_key(k, row) + " = " + vector_text(t.matrix[i].row(row).transpose()) + "  # row of K" +
             std::to_string(k) + " giving tool " + kRowNames[row] + ", " + k_unit + per + "\n";
  }
  return out;
}

}  // namespace

std::string calibration_serial_problem(std::string_view serial) {
  if (serial.empty()) return "must not be empty";
  if (serial.size() > kMaxCalibrationSerialLength)
    return "is longer than " + std::to_string(kMaxCalibrationSerialLength) + " characters";
  for (const char c : serial)
    if (c <= ' ' || c > '~' || c == '"' || c == '\\')
      return "may hold only printable ASCII without spaces, quotes or backslashes (it is part of the id)";
  return {};
}

bool is_calibration_date(std::string_view s) {
  return s.size() == 10 && text::parse_utc_time(std::string(s) + "T00:00:00Z");
}

ToolCalibration parse_calibration(std::string_view text, const std::string& name) {
  ConfigReader r = ConfigReader::from_string(text, name);
  ToolCalibration cal;
  for (const char* key : {"format", "version", "id", "serial", "made", "valid_until", "made_by"})
    require(r, "calibration", key);
  if (r.string("calibration", "format", "") != kCalibrationFormat)
    r.fail("calibration", "format", "must be \"" + std::string(kCalibrationFormat) + "\"");
  r.integer("calibration", "version", kCalibrationFormatVersion, kCalibrationFormatVersion, kCalibrationFormatVersion);
  cal.id = r.string("calibration", "id", "");
  if (cal.id.empty()) r.fail("calibration", "id", "must not be empty");
  if (cal.id.size() > kMaxCalibrationIdLength)
    r.fail("calibration", "id", "is longer than " + std::to_string(kMaxCalibrationIdLength) + " characters");
  for (const char c : cal.id)
    if (c <= ' ' || c > '~' || c == '"' || c == '\\')
      r.fail("calibration", "id", "may hold only printable ASCII without spaces, quotes or backslashes");
  cal.serial = r.string("calibration", "serial", "");
  if (const std::string why = calibration_serial_problem(cal.serial); !why.empty())
    r.fail("calibration", "serial", why);
  cal.made_utc = r.string("calibration", "made", "");
  if (!text::parse_utc_time(cal.made_utc))
    r.fail("calibration", "made", "must be a UTC time such as 2026-12-17T10:00:00Z");
  cal.valid_until = r.string("calibration", "valid_until", "");
  if (!is_calibration_date(cal.valid_until)) r.fail("calibration", "valid_until", "must be a date such as 2027-06-30");
  // Valid through the whole of that day, UTC.
  constexpr std::int64_t kDayNs = 86'400'000'000'000;
  const std::int64_t day = *text::parse_utc_time(cal.valid_until + "T00:00:00Z");
  cal.valid_until_end_utc_ns = day > std::numeric_limits<std::int64_t>::max() - kDayNs
                                   ? std::numeric_limits<std::int64_t>::max()  // past 2262: never, in int64 ns
                                   : day + kDayNs;
  cal.made_by = r.string("calibration", "made_by", "");

  for (const char* key : {"reference_c", "min_c", "max_c"}) require(r, "temperature", key);
  cal.reference_temp_c = r.number("temperature", "reference_c", 25.0, -60.0, 250.0);
  cal.temp_min_c = r.number("temperature", "min_c", 25.0, -60.0, 250.0);
  cal.temp_max_c = r.number("temperature", "max_c", 25.0, -60.0, 250.0);
  if (!(cal.temp_min_c < cal.temp_max_c))
    r.fail("temperature", "max_c", "the valid range is empty: max_c must be above min_c");

  for (const char* key : {"gravity_g", "field_nt", "dip_deg"}) require(r, "residuals", key);
  cal.residual_gravity_g = r.number("residuals", "gravity_g", 0.0, 0.0, 1.0);
  cal.residual_field_nt = r.number("residuals", "field_nt", 0.0, 0.0, 1e5);
  cal.residual_dip_deg = r.number("residuals", "dip_deg", 0.0, 0.0, 90.0);

  cal.accelerometer = read_triad(r, "accelerometer");
  cal.magnetometer = read_triad(r, "magnetometer");
  r.finish();
  if (const auto p = cal.check()) {
    const char* table = p->triad == CalibrationProblem::Triad::magnetometer ? "magnetometer" : "accelerometer";
    r.fail(table, "k0_x", to_string(*p));
  }
  // The id names the content, so a survey's calibration id says exactly which
  // coefficients computed it: a file changed after it was made is refused.
  if (const std::string want = calibration_id(cal); want != cal.id)
    r.fail("calibration", "id",
           "does not name this content (its content's id is " + want +
               "): the file was changed after it was made; make it again with mwdctl calibrate-tool");
  return cal;
}

ToolCalibration read_calibration_file(const std::string& path) {
  SmallFileOptions options;
  options.max_bytes = 256 * 1024;  // a calibration file is a few kilobytes
  options.regular_only = true;
  const SmallFile file = read_small_file(path, options);
  if (!file.ok()) throw ConfigError(file.error);
  return parse_calibration(file.bytes, path);
}

std::string calibration_file_text(const ToolCalibration& cal) {
  std::string out =
      "# A tool's sensor calibration (docs/calibration.md): calibrated = K(T) * (raw - b(T)),\n"
      "# each coefficient a polynomial in (T - reference_c). Do not edit by hand: the id names the content.\n";
  out += "\n[calibration]\nformat = " + quoted(kCalibrationFormat) +
         "\nversion = " + std::to_string(kCalibrationFormatVersion) + "\nid = " + quoted(cal.id) +
         "\nserial = " + quoted(cal.serial) + "\nmade = " + quoted(cal.made_utc) +
         "\nvalid_until = " + quoted(cal.valid_until) + "\nmade_by = " + quoted(cal.made_by) + "\n";
  out += "\n[temperature]\nreference_c = " + number_text(cal.reference_temp_c) +
         "\nmin_c = " + number_text(cal.temp_min_c) + "\nmax_c = " + number_text(cal.temp_max_c) + "\n";
  out += "\n[residuals]  # RMS over the stand positions\ngravity_g = " + number_text(cal.residual_gravity_g) +
         "\nfield_nt = " + number_text(cal.residual_field_nt) + "\ndip_deg = " + number_text(cal.residual_dip_deg) +
         "\n";
  out += triad_text("accelerometer", cal.accelerometer, "counts", "g per count");
  out += triad_text("magnetometer", cal.magnetometer, "counts", "nT per count");
  return out;
}

std::string calibration_id(const ToolCalibration& cal) {
  ToolCalibration blank = cal;
  blank.id.clear();
  const std::string text = calibration_file_text(blank);
  std::string date = cal.made_utc.size() >= 10 ? cal.made_utc.substr(0, 10) : "00000000";
  std::string digits;
  for (const char c : date)
    if (c != '-') digits += c;
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08X", crc32(text));
  return cal.serial + "-" + digits + "-" + crc;
}

}  // namespace mwd::daemon
