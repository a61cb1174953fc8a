#include "daemon/survey_store.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "daemon/base/log.hpp"
#include "daemon/state_directory.hpp"
#include "survey_log/survey_log_reader.hpp"

namespace mwd::daemon {

namespace {
constexpr const char* kCause = "survey-log";
}

SurveyStore::SurveyStore(std::string directory, double retry_interval_s)
    : dir_(std::move(directory)), retry_interval_s_(retry_interval_s) {}

std::string SurveyStore::path() const {
  return log_ ? log_->path() : dir_ + "/" + std::string(survey_log::kSurveyLogFileName);
}

void SurveyStore::open(std::int64_t mono_ns) {
  std::string error;
  if (!try_open(mono_ns, error, true)) {
    // The ids of the surveys already in the log, if it can at least be read,
    // so that a refused survey does not claim an id that is taken.
    std::ifstream in(path(), std::ios::binary);
    if (in) {
      const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      next_id_ = std::max(next_id_, survey_log::read_survey_log(bytes).report.max_id + 1);
    }
    failed(error);
    return;
  }
  for (const std::string& w : log_->open_report().warnings) log::warning(w);
  log::info(log_->path() + ": " + std::to_string(log_->open_report().records) + " surveys; the next is " +
            std::to_string(log_->next_id()) + "; log id " + log_->log_id());
}

bool SurveyStore::try_open(std::int64_t mono_ns, std::string& error, bool at_start) {
  last_try_ns_ = mono_ns;
  if (!ensure_directory(dir_, error)) return false;
  try {
    survey_log::SurveyLog fresh(dir_);
    next_id_ = std::max(next_id_, fresh.next_id());
    if (log_ && log_->size() > 0) {
      // The open log's file was removed: its records go into the new one.
      if (fresh.size() == 0) {
        if (!fresh.carry_over(*log_, error)) return false;
        usable("the survey log " + log_->path() + " was removed while mwdd ran; created it again with the " +
               "surveys mwdd still held (" + std::to_string(log_->size()) + " bytes) and their log id " +
               fresh.log_id() + ", the next is " + std::to_string(fresh.next_id()));
      } else {
        records_ = fresh.surveys_at_open();
        log_opened(fresh);
        usable("the survey log " + log_->path() + " was replaced while mwdd ran; appending to the new file (" +
               std::to_string(fresh.open_report().records) + " surveys, log id " + fresh.log_id() + "), the next is " +
               std::to_string(std::max(next_id_, fresh.next_id())));
      }
    } else {
      records_ = fresh.surveys_at_open();
      log_opened(fresh);
      if (failing_)
        usable("the survey log " + fresh.path() + " can be written again, the next survey is " +
               std::to_string(std::max(next_id_, fresh.next_id())));
    }
    const std::uint64_t keep = next_id_;
    log_.emplace(std::move(fresh));
    next_id_ = keep;
    return true;
  } catch (const survey_log::SurveyLogInUse&) {
    if (at_start) throw;  // another mwdd owns this directory
    error = "survey log " + path() + " is in use by another process";
    return false;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

void SurveyStore::check(std::int64_t mono_ns) {
  if (log_ && !log_->removed()) return;  // the usual case: one stat and one fstat
  // A removal just noticed is dealt with now; a log that could not be
  // opened (or created again) is retried every retry interval.
  const bool just_removed = log_ && !failing_;
  if (!just_removed && static_cast<double>(mono_ns - last_try_ns_) * 1e-9 < retry_interval_s_) return;
  std::string error;
  if (!try_open(mono_ns, error))
    failed((log_ ? "the survey log " + log_->path() + " was removed while mwdd ran and cannot be created again: "
                 : std::string()) +
           error);
}

bool SurveyStore::append(StationSurvey& s, std::int64_t mono_ns, std::string& error) {
  if (!log_ || log_->removed()) {
    std::string open_error;
    if (!try_open(mono_ns, open_error)) {
      s.id = next_id();
      error = open_error;
      failed(error);
      ++refused_;
      return false;
    }
  }
  s.id = std::max(next_id_, log_->next_id());
  if (!log_->append(s, error)) {
    failed(error);
    ++refused_;
    return false;
  }
  next_id_ = log_->next_id();
  try {
    records_.push_back(s);
  } catch (const std::bad_alloc&) {
    log::limited(
        log::Level::error, kCause,
        "out of memory: survey " + std::to_string(s.id) + " is logged but not offered to \"surveys\" requests");
  }
  if (failing_) usable("the survey log " + log_->path() + " can be written again");
  return true;
}

std::vector<const StationSurvey*> SurveyStore::records_after(std::uint64_t since, std::size_t limit, bool& more) const {
  std::vector<const StationSurvey*> out;
  more = false;
  for (const StationSurvey& s : records_) {
    if (s.id <= since) continue;
    if (out.size() == limit) {
      more = true;
      break;
    }
    out.push_back(&s);
  }
  return out;
}

void SurveyStore::log_opened(const survey_log::SurveyLog& log) {
  switch (log.opened()) {
    case survey_log::SurveyLogOpened::existing: return;
    case survey_log::SurveyLogOpened::created:
      log::notice(log.path() + ": a new survey log, log id " + log.log_id());
      return;
    case survey_log::SurveyLogOpened::upgraded:
      log::notice(log.path() + ": upgraded from format version 1 to 2, log id " + log.log_id() + ": a header line " +
                  "put before its " + std::to_string(log.open_report().records) + " surveys, which are as they were");
      return;
  }
}

void SurveyStore::failed(const std::string& error) {
  if (failing_) return;  // said once; each refused survey has its own line (the caller's)
  failing_ = true;
  log::limited(log::Level::error, kCause,
               "survey log unusable: " + error +
                   "; mwdd goes on surveying and serving, refuses each survey it cannot log "
                   "(STATION \"logged\":false), and tries again every few seconds");
}

void SurveyStore::usable(const std::string& how) {
  log::limited(log::Level::notice, kCause, how);
  failing_ = false;
}

}  // namespace mwd::daemon
