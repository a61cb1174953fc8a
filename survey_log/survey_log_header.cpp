#include "survey_log/survey_log_header.hpp"

#include <time.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <utility>

#include "survey_log/checked_line.hpp"
#include "survey_log/log_id.hpp"
#include "text/json_writer.hpp"
#include "text/utc_time.hpp"

namespace mwd::survey_log {

namespace {

constexpr std::string_view kHeaderStart = "{\"format\":\"mwdd-survey-log\"";

// 2026-07-02T05:00:00.000Z: the shape of text::UtcForm::iso_milli.
bool is_utc_ms(std::string_view t) {
  constexpr std::string_view kShape = "dddd-dd-ddTdd:dd:dd.dddZ";
  if (t.size() != kShape.size()) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (kShape[i] == 'd' ? (t[i] < '0' || t[i] > '9') : t[i] != kShape[i]) return false;
  return true;
}

SurveyLogHeaderParse fail(std::string reason) {
  SurveyLogHeaderParse r;
  r.error = std::move(reason);
  return r;
}

SurveyLogHeaderParse parse_checked(std::string_view line) {
  if (std::string crc_error = check_crc_member(line, "survey log header"); !crc_error.empty())
    return fail(std::move(crc_error));
  const nlohmann::json doc = nlohmann::json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail("checksum matches but the line is not valid JSON");
  if (!doc.is_object()) return fail("not a JSON object");
  const auto format = doc.find("format");
  if (format == doc.end() || !format->is_string() || format->get<std::string>() != kSurveyLogFormat)
    return fail("\"format\" is not \"mwdd-survey-log\"");
  const auto version = doc.find("version");
  if (version == doc.end() || !version->is_number_integer()) return fail("\"version\" is not a whole number");
  if (version->get<std::int64_t>() != kSurveyLogFormatVersion)
    return fail("log format version " + std::to_string(version->get<std::int64_t>()) +
                " is not supported (this build reads " + std::to_string(kSurveyLogFormatVersion) + ")");
  const auto id = doc.find("log_id");
  if (id == doc.end() || !id->is_string() || !is_log_id(id->get<std::string>()))
    return fail("\"log_id\" is not a lower-case UUID version 4");
  const auto created = doc.find("created_utc");
  if (created == doc.end() || !created->is_string() || !is_utc_ms(created->get<std::string>()))
    return fail("\"created_utc\" is not a UTC time like 2026-07-02T05:00:00.000Z");
  SurveyLogHeaderParse r;
  r.header = SurveyLogHeader{id->get<std::string>(), created->get<std::string>()};
  return r;
}

}  // namespace

std::string survey_log_header_line(const SurveyLogHeader& h) {
  std::string out;
  text::JsonWriter w(out);
  w.begin()
      .field("format", kSurveyLogFormat)
      .field("version", kSurveyLogFormatVersion)
      .field("log_id", h.log_id)
      .field("created_utc", h.created_utc);
  end_with_crc_member(w);
  w.finish_line();
  return out;
}

bool new_survey_log_header(SurveyLogHeader& h, std::string& error) {
  if (!make_log_id(h.log_id, error)) return false;
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  h.created_utc =
      text::utc_time_text(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec, text::UtcForm::iso_milli);
  return true;
}

bool looks_like_survey_log_header(std::string_view line) noexcept { return line.starts_with(kHeaderStart); }

SurveyLogHeaderParse parse_survey_log_header(std::string_view line) noexcept {
  if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
  try {
    return parse_checked(line);
  } catch (const std::exception& e) {  // out of memory
    SurveyLogHeaderParse r;
    try {
      r.error = std::string("unreadable header: ") + e.what();
    } catch (...) {
    }
    return r;
  } catch (...) {
    return SurveyLogHeaderParse{};
  }
}

}  // namespace mwd::survey_log
