#include "survey_log/survey_record.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <nlohmann/json.hpp>

#include "survey_log/checked_line.hpp"
#include "text/utc_time.hpp"

namespace mwd::survey_log {

namespace {

// Decimals per kind of quantity: enough to carry what the sensors resolve.
constexpr int kAngleDecimals = 4;     // deg
constexpr int kFieldDecimals = 2;     // nT
constexpr int kGravityDecimals = 6;   // g
constexpr int kDepthDecimals = 3;     // m

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void put_fixed(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[400];  // the largest double has 309 integer digits
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) {
    out += "null";
    return;
  }
  std::string_view text(buf, static_cast<std::size_t>(r.ptr - buf));
  // A tiny negative value rounds to "-0.0000"; write it as a plain zero.
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string_view::npos) text.remove_prefix(1);
  out += text;
}

template <typename Int>
void put_int(std::string& out, Int v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

void put_bool(std::string& out, bool v) { out += v ? "true" : "false"; }

void put_vec3(std::string& out, const Eigen::Vector3d& v, int decimals) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    put_fixed(out, v[i], decimals);
  }
  out += ']';
}

void put_check(std::string& out, const char* name, const QcCheck& c, int decimals) {
  out += '"';
  out += name;
  out += "\":{\"checked\":";
  put_bool(out, c.checked);
  out += ",\"pass\":";
  put_bool(out, c.pass);
  out += ",\"value\":";
  put_fixed(out, c.value, decimals);
  out += ",\"reference\":";
  put_fixed(out, c.reference, decimals);
  out += ",\"limit\":";
  put_fixed(out, c.limit, decimals);
  out += '}';
}

// ---- reading ---------------------------------------------------------------

using nlohmann::json;

// Each getter leaves a reason in err and returns false when the member is
// missing or of the wrong type.
const json* member(const json& obj, const char* key, std::string& err) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    err = std::string("missing \"") + key + "\"";
    return nullptr;
  }
  return &*it;
}

bool wrong(const char* key, const char* what, std::string& err) {
  err = std::string("\"") + key + "\" is not " + what;
  return false;
}

bool get_number(const json& obj, const char* key, double& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (v->is_null()) {
    out = kNaN;
    return true;
  }
  if (!v->is_number()) return wrong(key, "a number", err);
  out = v->get<double>();
  return true;
}

bool get_bool(const json& obj, const char* key, bool& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (!v->is_boolean()) return wrong(key, "true or false", err);
  out = v->get<bool>();
  return true;
}

bool get_u64(const json& obj, const char* key, std::uint64_t& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (!v->is_number_unsigned()) return wrong(key, "a whole number >= 0", err);
  out = v->get<std::uint64_t>();
  return true;
}

bool get_i64(const json& obj, const char* key, std::int64_t& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (v->is_number_unsigned()) {
    if (v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      return wrong(key, "a 64-bit whole number", err);
    out = static_cast<std::int64_t>(v->get<std::uint64_t>());
    return true;
  }
  if (!v->is_number_integer()) return wrong(key, "a whole number", err);
  out = v->get<std::int64_t>();
  return true;
}

bool get_string(const json& obj, const char* key, std::string& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (!v->is_string()) return wrong(key, "a string", err);
  out = v->get<std::string>();
  return true;
}

bool get_vec3(const json& obj, const char* key, Eigen::Vector3d& out, std::string& err) {
  const json* v = member(obj, key, err);
  if (!v) return false;
  if (!v->is_array() || v->size() != 3) return wrong(key, "an array of 3 numbers", err);
  for (std::size_t i = 0; i < 3; ++i) {
    const json& e = (*v)[i];
    if (e.is_null()) out[static_cast<Eigen::Index>(i)] = kNaN;
    else if (e.is_number()) out[static_cast<Eigen::Index>(i)] = e.get<double>();
    else return wrong(key, "an array of 3 numbers", err);
  }
  return true;
}

bool get_check(const json& qc, const char* key, QcCheck& c, std::string& err) {
  const json* v = member(qc, key, err);
  if (!v) return false;
  if (!v->is_object()) return wrong(key, "an object", err);
  if (get_bool(*v, "checked", c.checked, err) && get_bool(*v, "pass", c.pass, err) &&
      get_number(*v, "value", c.value, err) && get_number(*v, "reference", c.reference, err) &&
      get_number(*v, "limit", c.limit, err))
    return true;
  err = std::string("qc.") + key + ": " + err;
  return false;
}

bool parse_trigger(std::string_view s, SurveyTrigger& t) {
  for (const SurveyTrigger c : {SurveyTrigger::still, SurveyTrigger::command})
    if (s == to_string(c)) return t = c, true;
  return false;
}

bool parse_toolface_kind(std::string_view s, ToolfaceKind& k) {
  for (const ToolfaceKind c : {ToolfaceKind::gravity, ToolfaceKind::magnetic})
    if (s == to_string(c)) return k = c, true;
  return false;
}

bool parse_model(std::string_view s, CorrectionModel& m) {
  for (const CorrectionModel c : {CorrectionModel::none, CorrectionModel::polynomial, CorrectionModel::vector,
                                  CorrectionModel::vector_polynomial})
    if (s == to_string(c)) return m = c, true;
  return false;
}

SurveyLineParse fail(std::string reason) {
  SurveyLineParse r;
  r.error = std::move(reason);
  return r;
}

SurveyLineParse parse_checked(std::string_view line) {
  if (std::string crc_error = check_crc_member(line, "survey record"); !crc_error.empty())
    return fail(std::move(crc_error));

  const json doc = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail("checksum matches but the line is not valid JSON");
  if (!doc.is_object()) return fail("not a JSON object");

  std::string err;
  std::string text;
  if (!get_string(doc, "format", text, err)) return fail(err);
  if (text != kSurveyFormat) return fail("format is \"" + text + "\", not \"mwdd-survey\"");
  std::int64_t version = 0;
  if (!get_i64(doc, "version", version, err)) return fail(err);
  if (version != kSurveyFormatVersion)
    return fail("format version " + std::to_string(version) + " is not supported (this build reads " +
                std::to_string(kSurveyFormatVersion) + ")");

  StationSurvey s;
  std::uint64_t frames = 0;
  if (!get_u64(doc, "id", s.id, err) || !get_string(doc, "utc", text, err) ||
      !get_i64(doc, "utc_ns", s.utc_ns, err))
    return fail(err);
  if (!get_string(doc, "trigger", text, err)) return fail(err);
  if (!parse_trigger(text, s.trigger)) return fail("unknown trigger \"" + text + "\"");
  if (!get_number(doc, "md_m", s.md_m, err) || !get_u64(doc, "frames", frames, err)) return fail(err);
  if (frames > std::numeric_limits<std::uint32_t>::max()) return fail("\"frames\" is out of range");
  s.frames = static_cast<std::uint32_t>(frames);
  if (!get_vec3(doc, "g", s.g, err) || !get_vec3(doc, "h", s.h, err) ||
      !get_number(doc, "inclination_deg", s.inclination_deg, err) ||
      !get_bool(doc, "azimuth_defined", s.azimuth_defined, err) ||
      !get_number(doc, "azimuth_raw_deg", s.azimuth_raw_deg, err) ||
      !get_number(doc, "azimuth_vector_deg", s.azimuth_vector_deg, err) ||
      !get_number(doc, "azimuth_compensated_deg", s.azimuth_compensated_deg, err) ||
      !get_number(doc, "azimuth_true_deg", s.azimuth_true_deg, err) ||
      !get_number(doc, "azimuth_grid_deg", s.azimuth_grid_deg, err) ||
      !get_number(doc, "toolface_deg", s.toolface_deg, err) || !get_string(doc, "toolface_kind", text, err))
    return fail(err);
  if (!parse_toolface_kind(text, s.toolface_kind)) return fail("unknown toolface_kind \"" + text + "\"");
  if (!get_number(doc, "total_gravity_g", s.total_gravity, err) ||
      !get_number(doc, "total_field_nt", s.total_field, err) || !get_number(doc, "dip_deg", s.dip_deg, err))
    return fail(err);
  const json* qc = member(doc, "qc", err);
  if (!qc) return fail(err);
  if (!qc->is_object()) return fail("\"qc\" is not an object");
  bool qc_pass = false;  // derived from the checks; read only to validate the type
  if (!get_bool(*qc, "pass", qc_pass, err)) return fail("qc: " + err);
  if (!get_check(*qc, "gravity", s.qc.gravity, err) || !get_check(*qc, "field", s.qc.field, err) ||
      !get_check(*qc, "dip", s.qc.dip, err))
    return fail(err);
  if (!get_string(doc, "model", text, err)) return fail(err);
  if (!parse_model(text, s.model)) return fail("unknown model \"" + text + "\"");
  if (!get_u64(doc, "fit_id", s.fit_id, err)) return fail(err);

  SurveyLineParse r;
  r.survey = s;
  return r;
}

}  // namespace

void append_survey_json_line(const StationSurvey& s, std::string& out) {
  const std::size_t start = out.size();
  out += "{\"format\":\"";
  out += kSurveyFormat;
  out += "\",\"version\":";
  put_int(out, kSurveyFormatVersion);
  out += ",\"id\":";
  put_int(out, s.id);
  out += ",\"utc\":\"";
  char utc[text::kUtcTextMax];
  out.append(utc, text::format_utc_time(s.utc_ns, text::UtcForm::iso_milli, utc));
  out += "\",\"utc_ns\":";
  put_int(out, s.utc_ns);
  out += ",\"trigger\":\"";
  out += to_string(s.trigger);
  out += "\",\"md_m\":";
  put_fixed(out, s.md_m, kDepthDecimals);
  out += ",\"frames\":";
  put_int(out, s.frames);
  out += ",\"g\":";
  put_vec3(out, s.g, kGravityDecimals);
  out += ",\"h\":";
  put_vec3(out, s.h, kFieldDecimals);
  out += ",\"inclination_deg\":";
  put_fixed(out, s.inclination_deg, kAngleDecimals);
  out += ",\"azimuth_defined\":";
  put_bool(out, s.azimuth_defined);
  out += ",\"azimuth_raw_deg\":";
  put_fixed(out, s.azimuth_raw_deg, kAngleDecimals);
  out += ",\"azimuth_vector_deg\":";
  put_fixed(out, s.azimuth_vector_deg, kAngleDecimals);
  out += ",\"azimuth_compensated_deg\":";
  put_fixed(out, s.azimuth_compensated_deg, kAngleDecimals);
  out += ",\"azimuth_true_deg\":";
  put_fixed(out, s.azimuth_true_deg, kAngleDecimals);
  out += ",\"azimuth_grid_deg\":";
  put_fixed(out, s.azimuth_grid_deg, kAngleDecimals);
  out += ",\"toolface_deg\":";
  put_fixed(out, s.toolface_deg, kAngleDecimals);
  out += ",\"toolface_kind\":\"";
  out += to_string(s.toolface_kind);
  out += "\",\"total_gravity_g\":";
  put_fixed(out, s.total_gravity, kGravityDecimals);
  out += ",\"total_field_nt\":";
  put_fixed(out, s.total_field, kFieldDecimals);
  out += ",\"dip_deg\":";
  put_fixed(out, s.dip_deg, kAngleDecimals);
  out += ",\"qc\":{\"pass\":";
  put_bool(out, s.qc.pass());
  out += ',';
  put_check(out, "gravity", s.qc.gravity, kGravityDecimals);
  out += ',';
  put_check(out, "field", s.qc.field, kFieldDecimals);
  out += ',';
  put_check(out, "dip", s.qc.dip, kAngleDecimals);
  out += "},\"model\":\"";
  out += to_string(s.model);
  out += "\",\"fit_id\":";
  put_int(out, s.fit_id);
  out += ',';
  append_crc_member(out, start);
}

std::string survey_to_json_line(const StationSurvey& s) {
  std::string line;
  line.reserve(1024);
  append_survey_json_line(s, line);
  return line;
}

SurveyLineParse parse_survey_line(std::string_view line) noexcept {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  try {
    return parse_checked(line);
  } catch (const std::exception& e) {  // a type nlohmann rejects, or out of memory
    SurveyLineParse r;
    try {
      r.error = std::string("unreadable record: ") + e.what();
    } catch (...) {
    }
    return r;
  } catch (...) {
    return SurveyLineParse{};
  }
}

}  // namespace mwd::survey_log
