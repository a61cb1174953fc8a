#include "survey_log/survey_log.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "survey_log/survey_log_header.hpp"
#include "survey_log/survey_record.hpp"
#include "text/errno_text.hpp"
#include "text/utc_time.hpp"

namespace mwd::survey_log {

namespace {

using text::errno_text;

[[noreturn]] void throw_errno(const std::string& what, const std::string& path) {
  throw std::runtime_error(errno_text(what, path, errno));
}

std::string join(const std::string& dir, std::string_view name) {
  std::string p = dir.empty() ? std::string(".") : dir;
  if (p.back() != '/') p += '/';
  p += name;
  return p;
}

// Writes all of bytes; false with errno set on failure (0 bytes written
// counts as ENOSPC).
bool write_all(int fd, std::string_view bytes) noexcept {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) {
      errno = ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string read_all(int fd, const std::string& path, std::size_t size_hint) {
  std::string bytes;
  bytes.reserve(size_hint);
  char buf[65536];
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw_errno("cannot read survey log", path);
    if (n == 0) return bytes;
    bytes.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
}

// A new directory entry (the log, a torn copy) survives a power cut only
// once the directory itself is synced.
void sync_directory(const std::string& dir) {
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) throw_errno("cannot open directory", dir);
  if (::fsync(dfd) != 0) {
    const int e = errno;
    ::close(dfd);
    throw std::runtime_error(errno_text("cannot fsync directory", dir, e));
  }
  ::close(dfd);
}

std::string utc_stamp_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return text::utc_time_text(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec,
                             text::UtcForm::compact_seconds);
}

// Copies the torn bytes to PATH.torn-<UTC>[-N], synced, and returns its name.
std::string save_torn_tail(const std::string& directory, const std::string& path, std::string_view tail) {
  const std::string base = path + ".torn-" + utc_stamp_now();
  std::string copy;
  int cfd = -1;
  for (int n = 1; cfd < 0; ++n) {
    copy = n == 1 ? base : base + "-" + std::to_string(n);
    cfd = ::open(copy.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
    if (cfd < 0 && (errno != EEXIST || n >= 1000)) throw_errno("cannot create", copy);
  }
  if (!write_all(cfd, tail) || ::fsync(cfd) != 0) {
    const int e = errno;
    ::close(cfd);
    ::unlink(copy.c_str());
    throw std::runtime_error(errno_text("cannot write the torn tail to", copy, e));
  }
  ::close(cfd);
  sync_directory(directory);
  return copy;
}

// Opens PATH (creating it when missing) and takes the writer's lock. Then
// checks that PATH still names the file locked: a writer that upgraded the
// log renames a new file over it, and the lock on the old one means nothing.
int open_and_lock(const std::string& path, bool& created, struct stat& st) {
  for (int attempt = 1;; ++attempt) {
    created = false;
    int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) {
      fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_CREAT | O_EXCL, 0640);
      if (fd >= 0)
        created = true;
      else if (errno == EEXIST)
        fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
    }
    if (fd < 0) throw_errno("cannot open survey log", path);
    struct stat named {};
    try {
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        if (errno == EWOULDBLOCK)
          throw SurveyLogInUse("survey log " + path +
                               " is in use by another process (another mwdd on this state directory?)");
        throw_errno("cannot lock survey log", path);
      }
      if (::fstat(fd, &st) != 0) throw_errno("cannot stat survey log", path);
      if (!S_ISREG(st.st_mode)) throw std::runtime_error("survey log " + path + " is not a regular file");
      if (::stat(path.c_str(), &named) == 0 && named.st_dev == st.st_dev && named.st_ino == st.st_ino) return fd;
      if (attempt >= 10) throw std::runtime_error("survey log " + path + " keeps being replaced while it is opened");
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);  // replaced (or removed) between open and lock: open what the name holds now
  }
}

// Writes bytes to PATH.new (locked, with the mode and, where allowed, the
// owner of like), syncs it, renames it over PATH and syncs the directory.
// Returns the new file's descriptor (O_APPEND, locked), or -1 with a message:
// PATH is then as it was, unless only the directory's sync failed (the
// rename is done; the descriptor is closed all the same).
int replace_file(const std::string& directory, const std::string& path, std::string_view bytes, const struct stat& like,
                 std::string& error) {
  const std::string temp = path + ".new";
  // Only the holder of the log's lock writes PATH.new: a stale one (a crash
  // mid-upgrade) is simply overwritten.
  const int fd = ::open(temp.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_CREAT | O_TRUNC, 0640);
  if (fd < 0) {
    error = errno_text("cannot create", temp, errno);
    return -1;
  }
  auto fail = [&](const char* what, const std::string& name) {
    const int e = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    error = errno_text(what, name, e);
    return -1;
  };
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) return fail("cannot lock", temp);
  if (::fchmod(fd, like.st_mode & 07777) != 0) return fail("cannot set the mode of", temp);
  // Keep the owner when we may (mwdd run once as root must not leave the
  // service a log it cannot write); as the owner itself this changes nothing.
  if (::fchown(fd, like.st_uid, like.st_gid) != 0 && errno != EPERM) return fail("cannot set the owner of", temp);
  if (!write_all(fd, bytes)) return fail("cannot write", temp);
  if (::fsync(fd) != 0) return fail("cannot fsync", temp);
  if (::rename(temp.c_str(), path.c_str()) != 0) return fail("cannot rename it over", path);
  try {
    sync_directory(directory);
  } catch (const std::exception& e) {
    ::close(fd);
    error = e.what();
    return -1;
  }
  return fd;
}

}  // namespace

SurveyLog::SurveyLog(const std::string& directory)
    : directory_(directory.empty() ? std::string(".") : directory), path_(join(directory, kSurveyLogFileName)) {
  struct stat st {};
  if (::stat(directory_.c_str(), &st) != 0) throw_errno("survey log directory", directory_);
  if (!S_ISDIR(st.st_mode)) throw std::runtime_error("survey log directory " + directory_ + " is not a directory");

  bool created = false;
  fd_ = open_and_lock(path_, created, st);
  try {
    if (created) sync_directory(directory_);

    std::string bytes = read_all(fd_, path_, static_cast<std::size_t>(st.st_size));
    SurveyLogContents contents = read_survey_log(bytes);
    if (contents.report.header == SurveyLogHeaderState::damaged) {
      // Before anything is touched: not even a torn tail is cut off.
      const std::string why = contents.report.warnings.empty() ? std::string("line 1") : contents.report.warnings[0];
      throw SurveyLogHeaderDamaged(
          "survey log " + path_ + ": " + why + "; nothing is appended to it, because its " +
          std::to_string(contents.report.records) +
          " surveys must keep the log id they were given (a new one would make them new surveys to a "
          "receiver). Move it aside (mv " +
          path_ + " " + path_ +
          ".damaged) and a new log with a new log id "
          "is started; `mwdctl surveys --file " +
          path_ + ".damaged` still lists its surveys");
    }
    report_ = std::move(contents.report);
    surveys_ = std::move(contents.surveys);
    for (std::string& w : report_.warnings) w = path_ + ": " + w;

    if (report_.torn_tail_bytes > 0) {
      // Keep the torn bytes for whoever investigates, then cut them off so the
      // next line starts on a line of its own. Only the tail is touched.
      torn_copy_ = save_torn_tail(directory_, path_, std::string_view(bytes).substr(report_.complete_bytes));
      if (::ftruncate(fd_, static_cast<off_t>(report_.complete_bytes)) != 0)
        throw_errno("cannot cut the torn last record off", path_);
      if (::fsync(fd_) != 0) throw_errno("cannot fsync survey log", path_);
      report_.warnings.push_back(path_ + ": the last record was torn (" + std::to_string(report_.torn_tail_bytes) +
                                 " bytes of an interrupted write); copied to " + torn_copy_ + " and cut off");
    }
    if (report_.header == SurveyLogHeaderState::valid) {
      header_bytes_ = report_.header_bytes;
      log_id_ = report_.log_id;
      created_utc_ = report_.created_utc;
      size_ = report_.complete_bytes;
    } else {
      // A new log, or one of format version 1: a header first, written
      // aside with the records and renamed over, so never half done.
      SurveyLogHeader header;
      std::string error;
      if (!new_survey_log_header(header, error)) throw std::runtime_error("survey log " + path_ + ": " + error);
      std::string upgraded = survey_log_header_line(header);
      header_bytes_ = upgraded.size();
      upgraded.append(bytes, 0, report_.complete_bytes);
      const bool had_records = report_.complete_bytes > 0;
      const int fd = replace_file(directory_, path_, upgraded, st, error);
      if (fd < 0)
        throw std::runtime_error("cannot " +
                                 std::string(had_records ? "upgrade survey log " + path_ + " to format version 2"
                                                         : "write the header of survey log " + path_) +
                                 " (" + error + "); it is left as it was, without a log id" +
                                 (torn_copy_.empty()
                                      ? std::string()
                                      : " (but its torn last record, " + std::to_string(report_.torn_tail_bytes) +
                                            " bytes, was copied to " + torn_copy_ + " and cut off)"));
      close_fd();
      fd_ = fd;
      log_id_ = std::move(header.log_id);
      created_utc_ = std::move(header.created_utc);
      opened_ = had_records ? SurveyLogOpened::upgraded : SurveyLogOpened::created;
      size_ = upgraded.size();
    }
    next_id_ = report_.max_id + 1;
    line_.reserve(1024);
  } catch (...) {
    close_fd();
    throw;
  }
}

SurveyLog::~SurveyLog() { close_fd(); }

SurveyLog::SurveyLog(SurveyLog&& o) noexcept
    : directory_(std::move(o.directory_)),
      path_(std::move(o.path_)),
      fd_(std::exchange(o.fd_, -1)),
      size_(o.size_),
      header_bytes_(o.header_bytes_),
      log_id_(std::move(o.log_id_)),
      created_utc_(std::move(o.created_utc_)),
      opened_(o.opened_),
      dirty_tail_(o.dirty_tail_),
      next_id_(o.next_id_),
      report_(std::move(o.report_)),
      surveys_(std::move(o.surveys_)),
      torn_copy_(std::move(o.torn_copy_)),
      line_(std::move(o.line_)) {}

SurveyLog& SurveyLog::operator=(SurveyLog&& o) noexcept {
  if (this != &o) {
    close_fd();
    directory_ = std::move(o.directory_);
    path_ = std::move(o.path_);
    fd_ = std::exchange(o.fd_, -1);
    size_ = o.size_;
    header_bytes_ = o.header_bytes_;
    log_id_ = std::move(o.log_id_);
    created_utc_ = std::move(o.created_utc_);
    opened_ = o.opened_;
    dirty_tail_ = o.dirty_tail_;
    next_id_ = o.next_id_;
    report_ = std::move(o.report_);
    surveys_ = std::move(o.surveys_);
    torn_copy_ = std::move(o.torn_copy_);
    line_ = std::move(o.line_);
  }
  return *this;
}

void SurveyLog::close_fd() noexcept {
  if (fd_ >= 0) ::close(fd_);  // also releases the flock
  fd_ = -1;
}

bool SurveyLog::roll_back(std::uint64_t to, std::string& error) noexcept {
  if (::ftruncate(fd_, static_cast<off_t>(to)) == 0) return true;
  const int e = errno;
  dirty_tail_ = true;
  try {
    error += std::string("; could not take back the partial line (") + errno_text(e) + ")";
  } catch (...) {
  }
  return false;
}

bool SurveyLog::append(const StationSurvey& s, std::string& error) noexcept {
  try {
    if (fd_ < 0) {
      error = "survey log " + path_ + " is not open";
      return false;
    }
    line_.clear();
    std::uint64_t base = size_;  // where this append's bytes begin
    if (dirty_tail_) {
      // An earlier failed append left bytes behind that ftruncate could not
      // remove: try again, and failing that end the fragment with '\n' so it
      // becomes one corrupt line of its own rather than spoiling this record.
      struct stat st {};
      if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) {
        dirty_tail_ = false;
      } else if (::fstat(fd_, &st) == 0) {
        if (static_cast<std::uint64_t>(st.st_size) == size_) {
          dirty_tail_ = false;
        } else {
          line_ += '\n';
          base = static_cast<std::uint64_t>(st.st_size);
        }
      } else {
        error = errno_text("cannot stat survey log", path_, errno);
        return false;
      }
    }
    append_survey_json_line(s, line_);
    // O_APPEND and one write(): the line goes to the end in one piece unless
    // the disk fills or a fatal signal cuts it short; a short write goes on
    // from where it stopped.
    if (!write_all(fd_, line_)) {
      error = errno_text("cannot write survey " + std::to_string(s.id) + " to", path_, errno);
      roll_back(base, error);
      return false;
    }
    if (::fdatasync(fd_) != 0) {
      error = errno_text("cannot sync survey " + std::to_string(s.id) + " to", path_, errno);
      roll_back(base, error);  // not acknowledged, so not kept either
      return false;
    }
    size_ = base + line_.size();
    dirty_tail_ = false;
    if (s.id >= next_id_) next_id_ = s.id + 1;
    return true;
  } catch (...) {  // only std::bad_alloc can get here
    try {
      error = "out of memory writing the survey log";
    } catch (...) {
    }
    return false;
  }
}

bool SurveyLog::removed() const noexcept {
  if (fd_ < 0) return false;
  struct stat open_st {
  }, path_st{};
  if (::fstat(fd_, &open_st) != 0) return true;
  if (open_st.st_nlink == 0) return true;
  if (::stat(path_.c_str(), &path_st) != 0) return errno == ENOENT || errno == ENOTDIR;  // else: cannot tell
  return path_st.st_dev != open_st.st_dev || path_st.st_ino != open_st.st_ino;
}

bool SurveyLog::carry_over(const SurveyLog& old, std::string& error) noexcept {
  try {
    if (fd_ < 0 || old.fd_ < 0) {
      error = "survey log " + path_ + " is not open";
      return false;
    }
    if (size() != 0) {
      error = "survey log " + path_ + " is not empty: the surveys of the removed log are not copied into it";
      return false;
    }
    // Its header and its complete records, as they are: the same log id.
    std::string bytes = read_all(old.fd_, old.path_, static_cast<std::size_t>(old.size_));
    bytes.resize(std::min<std::size_t>(bytes.size(), static_cast<std::size_t>(old.size_)));
    if (bytes.size() != old.size_) {
      error = "cannot copy the removed log's surveys to " + path_ + ": the removed file is shorter than its surveys";
      return false;
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      error = errno_text("cannot stat survey log", path_, errno);
      return false;
    }
    std::string why;
    const int fd = replace_file(directory_, path_, bytes, st, why);
    if (fd < 0) {
      error = "cannot copy the removed log's surveys to " + path_ + ": " + why;
      return false;
    }
    close_fd();
    fd_ = fd;
    size_ = bytes.size();
    header_bytes_ = old.header_bytes_;
    log_id_ = old.log_id_;
    created_utc_ = old.created_utc_;
    opened_ = SurveyLogOpened::existing;
    dirty_tail_ = false;
    next_id_ = std::max(next_id_, old.next_id_);
    return true;
  } catch (const std::exception& e) {  // read_all: the removed file cannot be read; or out of memory
    try {
      error = e.what();
    } catch (...) {
    }
    return false;
  }
}

}  // namespace mwd::survey_log
