#include "survey_log/survey_record.hpp"

#include <algorithm>
#include <limits>
#include <new>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <utility>
#include <variant>

#include "survey_log/checked_line.hpp"
#include "text/json_writer.hpp"
#include "text/utc_time.hpp"

namespace mwd::survey_log {

namespace {

// ---- the record's members -------------------------------------------------
//
// One table says, in the order of the line, each member's name, where its
// value lives and how many decimals it is written with. The writer and the
// reader both walk it, so they cannot disagree on a name, an order or a type.
// Every member of a record's version is required; a record of version 1 has
// no "calibration" (since 2), which reads as an unknown calibration.

// Decimals per kind of quantity: enough to carry what the sensors resolve.
constexpr int kAngleDecimals = 4;    // deg
constexpr int kFieldDecimals = 2;    // nT
constexpr int kGravityDecimals = 6;  // g
constexpr int kDepthDecimals = 3;    // m

// Members that are not a plain member of StationSurvey.
struct FormatName {};     // "format": kSurveyFormat
struct FormatVersion {};  // "version": kSurveyFormatVersion
struct UtcText {};        // "utc": utc_ns as text; read as a string only (utc_ns is the value)
struct QcObject {};       // "qc": the pass flag and the three checks (kQcMembers)
// "calibration": {"id", "temperature_c" (null: none), "out_of_range", "expired"}
struct CalibrationObject {};

template <typename T>
using Of = T StationSurvey::*;

using Value = std::variant<FormatName, FormatVersion, UtcText, QcObject, CalibrationObject, Of<std::uint64_t>,
                           Of<std::int64_t>, Of<std::uint32_t>, Of<double>, Of<bool>, Of<Eigen::Vector3d>,
                           Of<SurveyTrigger>, Of<ToolfaceKind>, Of<CorrectionModel>>;

struct Member {
  const char* name;
  Value value;
  int decimals = 0;  // numbers
  int since = 1;     // the format version that added it
};

const Member kMembers[] = {
    {"format", FormatName{}},
    {"version", FormatVersion{}},
    {"id", &StationSurvey::id},
    {"utc", UtcText{}},
    {"utc_ns", &StationSurvey::utc_ns},
    {"trigger", &StationSurvey::trigger},
    {"md_m", &StationSurvey::md_m, kDepthDecimals},
    {"frames", &StationSurvey::frames},
    {"g", &StationSurvey::g, kGravityDecimals},
    {"h", &StationSurvey::h, kFieldDecimals},
    {"inclination_deg", &StationSurvey::inclination_deg, kAngleDecimals},
    {"azimuth_defined", &StationSurvey::azimuth_defined},
    {"azimuth_raw_deg", &StationSurvey::azimuth_raw_deg, kAngleDecimals},
    {"azimuth_vector_deg", &StationSurvey::azimuth_vector_deg, kAngleDecimals},
    {"azimuth_compensated_deg", &StationSurvey::azimuth_compensated_deg, kAngleDecimals},
    {"azimuth_true_deg", &StationSurvey::azimuth_true_deg, kAngleDecimals},
    {"azimuth_grid_deg", &StationSurvey::azimuth_grid_deg, kAngleDecimals},
    {"toolface_deg", &StationSurvey::toolface_deg, kAngleDecimals},
    {"toolface_kind", &StationSurvey::toolface_kind},
    {"total_gravity_g", &StationSurvey::total_gravity, kGravityDecimals},
    {"total_field_nt", &StationSurvey::total_field, kFieldDecimals},
    {"dip_deg", &StationSurvey::dip_deg, kAngleDecimals},
    {"qc", QcObject{}},
    {"model", &StationSurvey::model},
    {"fit_id", &StationSurvey::fit_id},
    {"calibration", CalibrationObject{}, 0, 2},
};
constexpr int kTemperatureDecimals = 2;  // degC, as the links carry it

// "qc": {"pass": whether every check made passed (derived from them; read
// only to check its type), then each check, its numbers with the decimals of
// its quantity}.
struct QcMember {
  const char* name;
  QcCheck SurveyQc::*check;
  int decimals;
};
const QcMember kQcMembers[] = {
    {"gravity", &SurveyQc::gravity, kGravityDecimals},
    {"field", &SurveyQc::field, kFieldDecimals},
    {"dip", &SurveyQc::dip, kAngleDecimals},
};

// One check: {"checked":..,"pass":..,"value":..,"reference":..,"limit":..}.
struct CheckMember {
  const char* name;
  std::variant<bool QcCheck::*, double QcCheck::*> value;
};
const CheckMember kCheckMembers[] = {
    {"checked", &QcCheck::checked},     {"pass", &QcCheck::pass},   {"value", &QcCheck::value},
    {"reference", &QcCheck::reference}, {"limit", &QcCheck::limit},
};

// The names an enumeration is written as (to_string) and read from.
constexpr SurveyTrigger kTriggers[] = {SurveyTrigger::still, SurveyTrigger::command};
constexpr ToolfaceKind kToolfaceKinds[] = {ToolfaceKind::gravity, ToolfaceKind::magnetic};
constexpr CorrectionModel kModels[] = {CorrectionModel::none, CorrectionModel::polynomial, CorrectionModel::vector,
                                       CorrectionModel::vector_polynomial};
template <typename E>
constexpr auto& names_of() {
  if constexpr (std::is_same_v<E, SurveyTrigger>)
    return kTriggers;
  else if constexpr (std::is_same_v<E, ToolfaceKind>)
    return kToolfaceKinds;
  else
    return kModels;
}

template <typename... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

// ---- writing ---------------------------------------------------------------

void write_check(text::JsonWriter& w, const QcMember& m, const QcCheck& c) {
  w.object(m.name);
  for (const CheckMember& cm : kCheckMembers)
    std::visit(Overloaded{[&](bool QcCheck::*b) { w.field(cm.name, c.*b); },
                          [&](double QcCheck::*d) { w.field(cm.name, c.*d, m.decimals); }},
               cm.value);
  w.end();
}

// A survey without a calibration id was read from a version-1 record (mwdd
// gives every survey its calibration's id): it is written back as version 1,
// so a record is always served exactly as the log holds it.
int version_of(const StationSurvey& s) noexcept { return s.calibration().empty() ? 1 : kSurveyFormatVersion; }

void write_member(text::JsonWriter& w, const Member& m, const StationSurvey& s) {
  std::visit(
      Overloaded{
          [&](FormatName) { w.field(m.name, kSurveyFormat); }, [&](FormatVersion) { w.field(m.name, version_of(s)); },
          [&](UtcText) {
            char utc[text::kUtcTextMax];
            const std::size_t n = text::format_utc_time(s.utc_ns, text::UtcForm::iso_milli, utc);
            w.field(m.name, std::string_view(utc, n));
          },
          [&](QcObject) {
            w.object(m.name).field("pass", s.qc.pass());
            for (const QcMember& q : kQcMembers) write_check(w, q, s.qc.*q.check);
            w.end();
          },
          [&](CalibrationObject) {
            w.object(m.name).field("id", s.calibration());
            w.field("temperature_c", s.temperature_c, kTemperatureDecimals);
            w.field("out_of_range", s.calibration_out_of_range).field("expired", s.calibration_expired).end();
          },
          [&](Of<std::uint64_t> p) { w.field(m.name, s.*p); }, [&](Of<std::int64_t> p) { w.field(m.name, s.*p); },
          [&](Of<std::uint32_t> p) { w.field(m.name, static_cast<std::uint64_t>(s.*p)); },
          [&](Of<double> p) { w.field(m.name, s.*p, m.decimals); }, [&](Of<bool> p) { w.field(m.name, s.*p); },
          [&](Of<Eigen::Vector3d> p) {
            w.array(m.name);
            for (int i = 0; i < 3; ++i) w.element((s.*p)[i], m.decimals);
            w.end_array();
          },
          [&](auto p) { w.field(m.name, to_string(s.*p)); },  // an enumeration, by name
      },
      m.value);
}

// ---- reading ---------------------------------------------------------------

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each getter leaves a reason in err and returns false when the member is
// missing or of the wrong type. The reasons are part of the format's
// behaviour (mwdctl and the journal show them): keep their words.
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
    if (e.is_null())
      out[static_cast<Eigen::Index>(i)] = kNaN;
    else if (e.is_number())
      out[static_cast<Eigen::Index>(i)] = e.get<double>();
    else
      return wrong(key, "an array of 3 numbers", err);
  }
  return true;
}

template <typename E>
bool get_enum(const json& obj, const char* key, E& out, std::string& err) {
  std::string text;
  if (!get_string(obj, key, text, err)) return false;
  for (const E e : names_of<E>())
    if (text == to_string(e)) return out = e, true;
  err = std::string("unknown ") + key + " \"" + text + "\"";
  return false;
}

bool read_check(const json& qc, const QcMember& m, QcCheck& c, std::string& err) {
  const json* v = member(qc, m.name, err);
  if (!v) return false;
  if (!v->is_object()) return wrong(m.name, "an object", err);
  for (const CheckMember& cm : kCheckMembers) {
    const bool ok = std::visit(Overloaded{[&](bool QcCheck::*b) { return get_bool(*v, cm.name, c.*b, err); },
                                          [&](double QcCheck::*d) { return get_number(*v, cm.name, c.*d, err); }},
                               cm.value);
    if (!ok) {
      err = std::string("qc.") + m.name + ": " + err;
      return false;
    }
  }
  return true;
}

bool read_member(const json& doc, const Member& m, StationSurvey& s, std::string& err) {
  return std::visit(
      Overloaded{
          [&](FormatName) {
            std::string text;
            if (!get_string(doc, m.name, text, err)) return false;
            if (text == kSurveyFormat) return true;
            err = "format is \"" + text + "\", not \"mwdd-survey\"";
            return false;
          },
          [&](FormatVersion) {
            std::int64_t version = 0;
            if (!get_i64(doc, m.name, version, err)) return false;
            if (version >= 1 && version <= kSurveyFormatVersion) return true;
            err = "format version " + std::to_string(version) + " is not supported (this build reads 1 to " +
                  std::to_string(kSurveyFormatVersion) + ")";
            return false;
          },
          [&](CalibrationObject) {
            const json* c = member(doc, m.name, err);
            if (!c) return false;
            if (!c->is_object()) return wrong(m.name, "an object", err);
            std::string id;
            const bool ok = get_string(*c, "id", id, err) && get_number(*c, "temperature_c", s.temperature_c, err) &&
                            get_bool(*c, "out_of_range", s.calibration_out_of_range, err) &&
                            get_bool(*c, "expired", s.calibration_expired, err);
            if (!ok) {
              err = "calibration: " + err;
              return false;
            }
            if (id.empty() || id.size() > kMaxCalibrationIdLength) {
              err = "calibration: \"id\" is empty or longer than " + std::to_string(kMaxCalibrationIdLength);
              return false;
            }
            std::copy(id.begin(), id.end(), s.calibration_id.begin());
            s.calibration_id[id.size()] = '\0';
            return true;
          },
          [&](UtcText) {
            std::string text;
            return get_string(doc, m.name, text, err);
          },
          [&](QcObject) {
            const json* qc = member(doc, m.name, err);
            if (!qc) return false;
            if (!qc->is_object()) return wrong(m.name, "an object", err);
            bool pass = false;
            if (!get_bool(*qc, "pass", pass, err)) {
              err = "qc: " + err;
              return false;
            }
            for (const QcMember& q : kQcMembers)
              if (!read_check(*qc, q, s.qc.*q.check, err)) return false;
            return true;
          },
          [&](Of<std::uint64_t> p) { return get_u64(doc, m.name, s.*p, err); },
          [&](Of<std::int64_t> p) { return get_i64(doc, m.name, s.*p, err); },
          [&](Of<std::uint32_t> p) {
            std::uint64_t v = 0;
            if (!get_u64(doc, m.name, v, err)) return false;
            if (v > std::numeric_limits<std::uint32_t>::max()) {
              err = std::string("\"") + m.name + "\" is out of range";
              return false;
            }
            s.*p = static_cast<std::uint32_t>(v);
            return true;
          },
          [&](Of<double> p) { return get_number(doc, m.name, s.*p, err); },
          [&](Of<bool> p) { return get_bool(doc, m.name, s.*p, err); },
          [&](Of<Eigen::Vector3d> p) { return get_vec3(doc, m.name, s.*p, err); },
          [&](auto p) { return get_enum(doc, m.name, s.*p, err); },
      },
      m.value);
}

SurveyLineParse fail(std::string reason) {
  SurveyLineParse r;
  r.error = std::move(reason);
  return r;
}

SurveyLineParse parse_members(const json& doc);

SurveyLineParse parse_checked(std::string_view line) {
  if (std::string crc_error = check_crc_member(line, "survey record"); !crc_error.empty())
    return fail(std::move(crc_error));

  const json doc = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail("checksum matches but the line is not valid JSON");
  return parse_members(doc);
}

SurveyLineParse parse_members(const json& doc) {
  if (!doc.is_object()) return fail("not a JSON object");

  StationSurvey s;
  std::string err;
  int version = 1;
  for (const Member& m : kMembers) {
    if (m.since > version) continue;
    if (!read_member(doc, m, s, err)) return fail(std::move(err));
    if (std::holds_alternative<FormatVersion>(m.value)) version = doc.at(m.name).get<int>();
  }
  SurveyLineParse r;
  r.survey = s;
  return r;
}

}  // namespace

void append_survey_json_line(const StationSurvey& s, std::string& out) {
  text::JsonWriter w(out);
  w.begin();
  for (const Member& m : kMembers)
    if (m.since <= version_of(s)) write_member(w, m, s);
  end_with_crc_member(w);
  if (w.finish_line() == 0) throw std::bad_alloc();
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

SurveyLineParse parse_survey_object(const nlohmann::json& record) noexcept {
  try {
    return parse_members(record);
  } catch (const std::exception& e) {
    SurveyLineParse r;
    try {
      r.error = std::string("unreadable record: ") + e.what();
    } catch (...) {
    }
    return r;
  }
}

}  // namespace mwd::survey_log
