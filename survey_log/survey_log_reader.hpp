// Reads the bytes of a survey log (surveys.jsonl): every complete line that
// passes its CRC and parses is a survey. A bad line with lines after it is
// corrupt (counted and skipped); the last line is a torn tail when it has no
// '\n' or does not pass: that is what an interrupted append leaves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/station_survey.hpp"

namespace mwd::survey_log {

struct SurveyLogReport {
  std::size_t records = 0;          // surveys read
  std::size_t corrupt_records = 0;  // bad lines followed by more lines
  std::size_t torn_tail_bytes = 0;  // bytes of the torn last line (0: none)
  std::size_t complete_bytes = 0;   // bytes before the torn tail: complete lines only
  std::uint64_t max_id = 0;         // highest survey id read (0: none)
  std::vector<std::string> warnings;
};

struct SurveyLogContents {
  std::vector<StationSurvey> surveys;  // in file order
  SurveyLogReport report;
};

// Any bytes give a result; nothing is thrown but std::bad_alloc.
SurveyLogContents read_survey_log(std::string_view bytes);

}  // namespace mwd::survey_log
