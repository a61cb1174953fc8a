// Reads the bytes of a survey log (surveys.jsonl): every complete line that
// passes its CRC and parses is a survey. A bad line with lines after it is
// corrupt (counted and skipped); the last line is a torn tail when it has no
// '\n' or does not pass: that is what an interrupted append leaves.
//
// The first line is the log's header in format version 2
// (survey_log_header.hpp); a log whose first line is a survey record (or an
// empty log) is of version 1, records only, and has no log id. A first line
// with lines after it that is neither a sound header nor a survey record is
// a damaged header: counted as corrupt, and the log id is unknown. (It may be
// the damaged first record of a version-1 log; nobody can tell, so neither
// reading is assumed.) A header alone that is torn or bad is a torn tail.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/station_survey.hpp"

namespace mwd::survey_log {

enum class SurveyLogHeaderState {
  none,     // format version 1 (records only) or an empty log: no log id
  valid,    // format version 2: log_id and created_utc are the header's
  damaged,  // the first line is neither a sound header nor a record: log id unknown
};

struct SurveyLogReport {
  std::size_t records = 0;          // surveys read
  std::size_t corrupt_records = 0;  // bad lines followed by more lines
  std::size_t torn_tail_bytes = 0;  // bytes of the torn last line (0: none)
  std::size_t complete_bytes = 0;   // bytes before the torn tail: complete lines only
  std::uint64_t max_id = 0;         // highest survey id read (0: none)
  SurveyLogHeaderState header = SurveyLogHeaderState::none;
  std::size_t header_bytes = 0;  // bytes of the header line with its '\n' (valid or damaged; 0: none)
  std::string log_id;            // the header's (valid only; empty: unknown)
  std::string created_utc;       // the header's (valid only)
  std::vector<std::string> warnings;
};

struct SurveyLogContents {
  std::vector<StationSurvey> surveys;  // in file order
  SurveyLogReport report;
};

// Any bytes give a result; nothing is thrown but std::bad_alloc.
SurveyLogContents read_survey_log(std::string_view bytes);

}  // namespace mwd::survey_log
