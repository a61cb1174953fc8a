// The durable survey log: DIR/surveys.jsonl, a header line with the log's
// own id (survey_log_header.hpp, format version 2), then one line per station
// survey (survey_record.hpp), only ever appended to. A survey counts as stored
// when append() has returned true: the line was written with one write() and
// fdatasync'd. Opening repairs only a torn last line (an append that was cut
// short): it is copied to surveys.jsonl.torn-<UTC> and cut off; nothing
// before it is ever rewritten, and corrupt lines in the middle stay as they are.
//
// A new log, and a version-1 log (records only, no header) when it is opened,
// get a header with a fresh log id: the header and the records (repaired as
// above) are written to surveys.jsonl.new, synced, renamed over the log and
// the directory synced, so that the log is either as it was or upgraded, its
// records byte for byte. A log whose first line is damaged (survey_log_reader.hpp)
// is not opened: its log id is unknown, and a new one must not be given to
// records that already had one.
//
// One process appends at a time (an exclusive flock on the file); readers
// such as `mwdctl surveys` read the file directly with read_survey_log().
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/station_survey.hpp"
#include "survey_log/survey_log_reader.hpp"

namespace mwd::survey_log {

inline constexpr std::string_view kSurveyLogFileName = "surveys.jsonl";

// Thrown by SurveyLog's constructor when another process holds the log.
class SurveyLogInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by SurveyLog's constructor when the log's header is damaged (or of
// a version this build does not read): the message says what to do.
class SurveyLogHeaderDamaged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What opening did to the file.
enum class SurveyLogOpened {
  existing,  // a log of format version 2, opened as it was (but a torn tail)
  created,   // a new log: its header only (also a version-1 log with no complete record)
  upgraded,  // a version-1 log: a header put before its records
};

class SurveyLog {
 public:
  // Opens (creating if needed) DIR/surveys.jsonl; the directory must exist.
  // Throws std::runtime_error naming the path on any failure: the directory
  // is missing, the file cannot be opened, read or locked (another mwdd), a
  // torn tail cannot be moved aside, or a header cannot be written (a new
  // log, or the upgrade of a version-1 log: the file is then as it was, but
  // for a torn tail moved aside). SurveyLogInUse when another process has it
  // locked; SurveyLogHeaderDamaged when its header is damaged (the file is
  // left as it is).
  explicit SurveyLog(const std::string& directory);
  ~SurveyLog();
  SurveyLog(SurveyLog&& other) noexcept;
  SurveyLog& operator=(SurveyLog&& other) noexcept;
  SurveyLog(const SurveyLog&) = delete;
  SurveyLog& operator=(const SurveyLog&) = delete;

  const std::string& path() const noexcept { return path_; }
  // The log's id (log_id.hpp), from its header: never empty once open.
  const std::string& log_id() const noexcept { return log_id_; }
  // When the header was written (ISO 8601 UTC).
  const std::string& created_utc() const noexcept { return created_utc_; }
  SurveyLogOpened opened() const noexcept { return opened_; }
  // What open found: counts, torn tail, warnings (also the repair's). Its
  // header members say what the file had before open (none for a log open
  // created or upgraded).
  const SurveyLogReport& open_report() const noexcept { return report_; }
  // The surveys in the file at open, in file order.
  const std::vector<StationSurvey>& surveys_at_open() const noexcept { return surveys_; }
  // Where the torn tail was copied to; empty when there was none.
  const std::string& torn_copy_path() const noexcept { return torn_copy_; }

  // The id for the next survey: one more than the highest id stored (1 for
  // an empty log). Advances with every successful append.
  std::uint64_t next_id() const noexcept { return next_id_; }

  // Writes the survey as one line and syncs it to disk. The caller sets
  // s.id (normally to next_id()). On failure (disk full, I/O error) returns
  // false with a message naming the file, and takes back any part of the
  // line that reached the file, so the next append starts on a clean line.
  bool append(const StationSurvey& s, std::string& error) noexcept;

  // True when path() no longer names the file this log has open: the file or
  // its directory was removed (or replaced) while the log was open. Appends
  // would still succeed, into a file nobody can find, so the owner must open
  // the log again (SurveyLog(directory)) before the next append.
  bool removed() const noexcept;

  // Makes this log, which must hold no record, a copy of old (a log whose
  // file was removed, still held open): old's header, so its log id, and its
  // complete records, written aside, synced and renamed over this one's file.
  // The surveys acknowledged before the removal are not lost with it, and
  // keep their identity. Ids go on after the highest of either. False with a
  // message on failure (this log is then as it was; but when only the sync of
  // the directory failed, the copy is in place under path() and this log
  // removed()).
  bool carry_over(const SurveyLog& old, std::string& error) noexcept;
  // Bytes of complete, acknowledged records in the file (after the header).
  std::uint64_t size() const noexcept { return size_ - header_bytes_; }

 private:
  void close_fd() noexcept;
  bool roll_back(std::uint64_t to, std::string& error) noexcept;

  std::string directory_;
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;  // bytes of complete, acknowledged lines (the header's too)
  std::uint64_t header_bytes_ = 0;
  std::string log_id_;
  std::string created_utc_;
  SurveyLogOpened opened_ = SurveyLogOpened::existing;
  bool dirty_tail_ = false;  // a failed append left bytes we could not take back
  std::uint64_t next_id_ = 1;
  SurveyLogReport report_;
  std::vector<StationSurvey> surveys_;
  std::string torn_copy_;
  std::string line_;  // reused line buffer: no allocation per append once warm
};

}  // namespace mwd::survey_log
