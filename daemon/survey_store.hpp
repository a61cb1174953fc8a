// The daemon's survey log through faults of the state directory. The log
// (survey_log/) is opened at start; when that fails (the directory is
// read-only, full, missing and cannot be created) mwdd still starts and
// surveys, and every survey it cannot log is refused loudly (the caller
// sends STATION "logged":false and an error line) instead of being lost. The
// log is tried again every retry interval and at every survey.
//
// When the log file or its directory is removed while mwdd runs, appends
// would go on succeeding into a file nobody can find. check() notices that,
// creates the directory again, opens a new log and copies the removed log's
// records into it (they are still readable through the open descriptor), so
// nothing acknowledged is lost and ids go on without reuse.
//
// Transitions are logged once each (rate-limited): the log became unusable,
// and the log is usable again. A log created (with its new log id) or
// upgraded from format version 1 is logged at notice priority. A log that
// cannot be upgraded, or whose header is damaged, is a log that cannot be
// written: surveys are refused, the log id is unknown, and it is tried again.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/station_survey.hpp"
#include "survey_log/survey_log.hpp"

namespace mwd::daemon {

class SurveyStore {
 public:
  explicit SurveyStore(std::string directory, double retry_interval_s = 5.0);

  // At start. Throws survey_log::SurveyLogInUse when another process holds
  // the log (two mwdd on one state directory is a configuration error);
  // any other failure is logged and the store starts without a log.
  void open(std::int64_t mono_ns);

  // Called about once a second: reopens a removed log, retries a log that
  // could not be opened (at most every retry interval).
  void check(std::int64_t mono_ns);

  // Sets s.id and appends s. True when the survey is in the log (synced);
  // false with the reason otherwise.
  bool append(StationSurvey& s, std::int64_t mono_ns, std::string& error);

  bool is_open() const noexcept { return log_.has_value(); }
  // The log's records with an id above since, oldest first, at most limit
  // of them (protocol 1.2 "surveys"); more is set when there are others after.
  std::vector<const StationSurvey*> records_after(std::uint64_t since, std::size_t limit, bool& more) const;
  std::uint64_t next_id() const noexcept { return log_ ? log_->next_id() : next_id_; }
  std::uint64_t refused() const noexcept { return refused_; }
  // The id of the log the records come from (survey_log/log_id.hpp); empty
  // when no log is open: unknown, never made up.
  std::string log_id() const { return log_ ? log_->log_id() : std::string(); }
  // The log is not usable now (cleared by the next append or reopen that works).
  bool failing() const noexcept { return failing_; }
  std::string path() const;

 private:
  bool try_open(std::int64_t mono_ns, std::string& error, bool at_start = false);
  void failed(const std::string& error);
  void usable(const std::string& how);
  static void log_opened(const survey_log::SurveyLog& log);

  std::string dir_;
  double retry_interval_s_;
  std::optional<survey_log::SurveyLog> log_;
  std::vector<StationSurvey> records_;  // what the log holds: read at open, then each append
  std::uint64_t next_id_ = 1;           // kept when the log is not open, so ids are never reused
  std::int64_t last_try_ns_ = 0;
  bool failing_ = false;
  std::uint64_t refused_ = 0;
};

}  // namespace mwd::daemon
