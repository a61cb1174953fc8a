// One station survey as one line of the survey log: a JSON object whose last
// member is the CRC-32 of every byte before it, then '\n':
//
//   {"format":"mwdd-survey","version":1,"id":7,...,"fit_id":3,"crc32":"1a2b3c4d"}
//
// The CRC covers the line from its '{' up to and including the ',' before
// "crc32"; it is written as 8 lower-case hex digits (checked_line.hpp). In
// surveys.jsonl of format version 2 the records follow the log's header
// line (survey_log_header.hpp); the records themselves are unchanged. Numbers are written with
// fixed decimals: angles 1e-4 deg, magnetic values 0.01 nT, gravity 1e-6 g,
// depth 1 mm; "utc" is utc_ns as text (text/utc_time.hpp, milliseconds,
// floored). A non-finite number is written as null and read back as NaN
// (md_m and azimuth_vector_deg are NaN when unknown).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/station_survey.hpp"

namespace mwd::survey_log {

inline constexpr std::string_view kSurveyFormat = "mwdd-survey";
// Version 2 adds "calibration"; version 1 records are still read.
inline constexpr int kSurveyFormatVersion = 2;

// Appends the line (with its '\n') to out; reuses out's capacity.
void append_survey_json_line(const StationSurvey& s, std::string& out);
std::string survey_to_json_line(const StationSurvey& s);

struct SurveyLineParse {
  std::optional<StationSurvey> survey;
  std::string error;  // why not, when survey is empty
};

// Accepts the line with or without its trailing '\n'. Checks the CRC first,
// then the JSON and every field; never throws.
SurveyLineParse parse_survey_line(std::string_view line) noexcept;

// The same record as a JSON object already parsed (a STATION line's "survey"
// as a display client received it): every field checked, the CRC not (the
// object's bytes are no longer the log's). Never throws.
SurveyLineParse parse_survey_object(const nlohmann::json& record) noexcept;

}  // namespace mwd::survey_log
