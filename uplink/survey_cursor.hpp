// The uplink's cursor, kept in its state directory (cursor.json): the survey
// log's id and the highest survey id up to which the broker acknowledged
// every survey. One line with the survey log's checksum member
// (survey_log/checked_line.hpp), replaced atomically, so a power cut leaves
// the old cursor or the new one, and a damaged file is noticed.
#pragma once

#include <cstdint>
#include <string>

namespace mwd::uplink {

struct SurveyCursor {
  std::string log_id;  // "" : no log seen yet
  std::uint64_t acked_id = 0;
};

class CursorFile {
 public:
  explicit CursorFile(std::string state_directory);

  // Reads the file. A missing file is a fresh start (false error, cursor 0).
  // A damaged one is moved aside (cursor.json.damaged-<ns>) and reported
  // in `error`: publishing starts again from the log's first survey, which
  // the centre removes as duplicates; nothing is lost.
  SurveyCursor load(std::string& error);

  // Writes the cursor (atomically). False with a reason; the caller retries.
  bool save(const SurveyCursor& cursor, std::string& error);

  const std::string& path() const noexcept { return path_; }

 private:
  std::string dir_;
  std::string path_;
};

// The file's one line (without the '\n'), and its reading: false when the
// line is not a valid cursor.
std::string format_cursor(const SurveyCursor& cursor);
bool parse_cursor(const std::string& line, SurveyCursor& cursor, std::string& why);

}  // namespace mwd::uplink
