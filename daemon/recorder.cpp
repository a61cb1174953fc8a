#include "daemon/recorder.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include "daemon/base/log.hpp"
#include "drivers/clock.hpp"
#include "record/block_codec.hpp"
#include "record/recording_header.hpp"
#include "text/errno_text.hpp"
#include "text/utc_time.hpp"

namespace mwd::daemon {

namespace {

constexpr std::int64_t kRetryNs = 5'000'000'000;  // after a failure, the next attempt
constexpr double kMiB = 1024.0 * 1024.0;

std::string random_run_id() {
  std::random_device rd;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", rd(), rd());
  return buf;
}

struct SetFile {
  std::string name;
  std::uint64_t bytes;
};

std::vector<SetFile> list_set(const std::string& dir) {
  std::vector<SetFile> files;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return files;
  const std::string suffix = record::kFileSuffix;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    struct stat st {};
    if (::stat((dir + "/" + name).c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    files.push_back({name, static_cast<std::uint64_t>(st.st_size)});
  }
  ::closedir(d);
  std::sort(files.begin(), files.end(), [](const SetFile& a, const SetFile& b) { return a.name < b.name; });
  return files;  // oldest first: names start with their UTC time
}

}  // namespace

Recorder::Recorder(const RecordConfig& config, std::string directory, RecordingRun run)
    : config_(config),
      directory_(std::move(directory)),
      run_(std::move(run)),
      run_id_(random_run_id()),
      queue_(config.queue_records),
      link_queue_(256) {
  status_.enabled = true;
  status_.directory = directory_;
}

Recorder::~Recorder() { stop(); }

void Recorder::set_start_state(std::string fit_state, std::uint64_t next_survey_id, bool at_run_start) {
  std::lock_guard lock(status_mutex_);
  if (at_run_start) {
    run_fit_state_ = fit_state;
    run_next_survey_id_ = next_survey_id;
  }
  start_fit_state_ = std::move(fit_state);
  start_next_survey_id_ = next_survey_id;
}

void Recorder::start() {
  if (started_) return;
  started_ = true;
  thread_ = std::thread([this] { writer_loop(); });
}

void Recorder::stop() noexcept {
  if (!started_) return;
  {
    std::lock_guard lock(wake_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  started_ = false;
}

bool Recorder::push(const record::Record& r) noexcept {
  if (queue_.push(r)) return true;
  queue_lost_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool Recorder::push_link(const record::Record& r) noexcept {
  if (link_queue_.push(r)) return true;
  queue_lost_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

RecorderStatus Recorder::status() const {
  std::lock_guard lock(status_mutex_);
  return status_;
}

std::string Recorder::header_json(std::int64_t created_utc_ns) const {
  record::RecordingHeader h;
  h.release = run_.release;
  h.run = run_id_;
  h.file_index = file_index_;
  h.created_utc_ns = created_utc_ns;
  h.link = run_.link;
  h.config_file = run_.config_path;
  h.config_toml = run_.config_toml;
  if (!run_.calibration.empty()) h.calibration = run_.calibration;
  std::lock_guard lock(status_mutex_);
  // The run's first file starts from the state the run started from, so a
  // replay of it is exact; later files carry the last fit installed before
  // them, which is not the whole processing state.
  h.start_exact = file_index_ == 0 && lost_unrecorded_ == 0;
  h.next_survey_id = h.start_exact ? run_next_survey_id_ : start_next_survey_id_;
  h.fit_state = h.start_exact ? run_fit_state_ : start_fit_state_;
  return record::header_to_json(h);
}

bool Recorder::below_free_floor() const noexcept {
  if (config_.min_free_percent <= 0.0) return false;
  struct statvfs v {};
  if (::statvfs(directory_.c_str(), &v) != 0 || v.f_blocks == 0) return false;
  return 100.0 * static_cast<double>(v.f_bavail) / static_cast<double>(v.f_blocks) < config_.min_free_percent;
}

void Recorder::enforce_limits() noexcept {
  try {
    std::vector<SetFile> files = list_set(directory_);
    std::uint64_t total = 0;
    for (const SetFile& f : files) total += f.bytes;
    const std::string current = file_.is_open() ? file_.path().substr(file_.path().rfind('/') + 1) : std::string();
    // Oldest first by name, never the file being written (after a wall-clock
    // step back its name may sort before older ones: it is skipped, not a stop).
    std::size_t kept = files.size();
    for (const SetFile& f : files) {
      if (!(static_cast<double>(total) > config_.max_mib * kMiB || below_free_floor())) break;
      if (f.name == current) continue;
      const std::string path = directory_ + "/" + f.name;
      if (::unlink(path.c_str()) != 0) {
        log::limited(log::Level::warning, "record-retention", "cannot remove " + path + ": " + text::errno_text(errno));
        break;
      }
      total -= f.bytes;
      --kept;
      log::limited(log::Level::info, "record-retention", "recording " + path + " removed (oldest of the set)");
    }
    std::lock_guard lock(status_mutex_);
    status_.files = kept;
    status_.set_bytes = total;
  } catch (const std::exception&) {
    // Out of memory listing the directory: tried again at the next file.
  }
}

void Recorder::failed(const std::string& error) noexcept {
  std::lock_guard lock(status_mutex_);
  ++status_.write_errors;
  if (status_.error.empty())
    log::warning("recording stopped: " + error +
                 "; mwdd, the survey log and all outputs carry on; recording resumes when it can");
  status_.error = error;
  status_.recording = false;
}

bool Recorder::ensure_file(std::int64_t now_mono_ns, std::string& error) {
  if (file_.is_open()) {
    const bool old = static_cast<double>(now_mono_ns - file_opened_mono_ns_) >= config_.file_hours * 3600e9;
    if (!old && static_cast<double>(file_.bytes()) < config_.file_mib * kMiB) return true;
    std::string e;
    file_.sync(e);
    file_.close();
  }
  if (::mkdir(directory_.c_str(), 0750) != 0 && errno != EEXIST) {
    error = "cannot create " + directory_ + ": " + text::errno_text(errno);
    return false;
  }
  const std::int64_t utc = clock_ns(CLOCK_REALTIME);
  char index[16];
  std::snprintf(index, sizeof index, "%04u", static_cast<unsigned>(file_index_ % 10000));
  const std::string path = directory_ + "/" + text::utc_time_text(utc, text::UtcForm::compact_seconds) + "-" + run_id_ +
                           "-" + index + record::kFileSuffix;
  if (!file_.create(path, header_json(utc), error)) return false;
  ++file_index_;  // every file of the run has its own index; 0 is the run's first
  file_opened_mono_ns_ = now_mono_ns;
  {
    std::lock_guard lock(status_mutex_);
    status_.file = path;
  }
  enforce_limits();
  return true;
}

void Recorder::write_batch(std::vector<record::Record>& batch, std::int64_t now) noexcept {
  if (batch.empty()) return;
  const std::size_t n = batch.size();
  if (now < retry_after_mono_ns_) {
    lost_unrecorded_ += n;
    return;
  }
  std::string error;
  if (below_free_floor()) {
    enforce_limits();
    if (below_free_floor()) {
      char pct[32];
      std::snprintf(pct, sizeof pct, "%.0f", config_.min_free_percent);
      failed("the file system of " + directory_ + " is below " + pct + " % free");
      file_.close();
      lost_unrecorded_ += n;
      retry_after_mono_ns_ = now + kRetryNs;
      return;
    }
  }
  try {
    if (!ensure_file(now, error)) {
      failed(error);
      lost_unrecorded_ += n;
      retry_after_mono_ns_ = now + kRetryNs;
      return;
    }
    if (lost_unrecorded_) {
      record::Record lost;
      lost.kind = record::RecordKind::lost;
      lost.count = lost_unrecorded_;
      batch.insert(batch.begin(), lost);
    }
    block_.clear();
    if (!record::encode_block(batch, config_.zstd_level, block_, error) || !file_.append(block_, error)) {
      if (lost_unrecorded_) batch.erase(batch.begin());
      failed(error);
      file_.close();
      lost_unrecorded_ += n;
      retry_after_mono_ns_ = now + kRetryNs;
      return;
    }
    if (!file_.sync(error)) {
      // The block is in the file (in the page cache): its records are not
      // lost, but the file is suspect; the next block goes into a new one.
      failed(error);
      file_.close();
      retry_after_mono_ns_ = now + kRetryNs;
      std::lock_guard lock(status_mutex_);
      status_.records += n;
      status_.lost += lost_unrecorded_;
      lost_unrecorded_ = 0;
      return;
    }
  } catch (const std::exception& e) {
    failed(std::string("cannot write a block: ") + e.what());
    file_.close();
    lost_unrecorded_ += n;
    retry_after_mono_ns_ = now + kRetryNs;
    return;
  }
  std::lock_guard lock(status_mutex_);
  if (!status_.error.empty())
    log::notice("recording resumed in " + file_.path() + "; " + std::to_string(lost_unrecorded_) +
                " records were not recorded while it was stopped");
  status_.error.clear();
  status_.recording = true;
  status_.records += n;
  status_.lost += lost_unrecorded_;
  status_.set_bytes += block_.size();
  lost_unrecorded_ = 0;
}

void Recorder::writer_loop() noexcept {
  std::vector<record::Record> batch, links;
  try {
    batch.reserve(std::min<std::size_t>(queue_.capacity(), 1 << 14));
  } catch (...) {
  }
  const auto interval = std::chrono::nanoseconds(static_cast<std::int64_t>(config_.flush_interval_s * 1e9));
  // The run's first file at once: its header is on disk from the start.
  try {
    std::string error;
    if (!ensure_file(clock_ns(CLOCK_MONOTONIC), error)) {
      failed(error);
      retry_after_mono_ns_ = clock_ns(CLOCK_MONOTONIC) + kRetryNs;
    }
  } catch (const std::exception& e) {
    failed(e.what());
  }
  while (true) {
    bool stopping = false;
    {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, interval, [this] { return stop_; });
      stopping = stop_;
    }
    try {
      // Frames first, then the link events: each goes after the last frame
      // delivered before it. One whose frames are not drained yet (still in
      // the pipeline's ring) waits for the next batch, or for the stop.
      std::uint64_t last_seq = last_frame_seq_;
      bool any_frame = have_frame_seq_;
      while (const record::Record* r = queue_.begin_read()) {
        batch.push_back(*r);
        if (r->kind == record::RecordKind::frame) {
          last_seq = r->frame.seq;
          any_frame = true;
        }
        queue_.commit_read();
      }
      while (const record::Record* r = link_queue_.begin_read()) {
        links.push_back(*r);
        link_queue_.commit_read();
      }
      std::vector<record::Record> merged;
      merged.reserve(batch.size() + links.size());
      std::size_t next_link = 0;
      for (const record::Record& r : batch) {
        while (next_link < links.size() && r.kind == record::RecordKind::frame &&
               r.frame.seq > links[next_link].after_seq)
          merged.push_back(links[next_link++]);
        merged.push_back(r);
      }
      std::vector<record::Record> later;
      for (; next_link < links.size(); ++next_link) {
        const bool drained = !any_frame ? links[next_link].after_seq == 0 : links[next_link].after_seq <= last_seq;
        if (drained || stopping)
          merged.push_back(links[next_link]);
        else
          later.push_back(links[next_link]);
      }
      links = std::move(later);
      batch = std::move(merged);
      last_frame_seq_ = last_seq;
      have_frame_seq_ = any_frame;
      if (const std::uint64_t dropped = queue_lost_.exchange(0)) {
        lost_unrecorded_ += dropped;
        log::limited(log::Level::warning, "record-queue",
                     "recording queue full: " + std::to_string(dropped) + " records not recorded");
      }
    } catch (const std::bad_alloc&) {
      lost_unrecorded_ += batch.size();
      batch.clear();
    }
    write_batch(batch, clock_ns(CLOCK_MONOTONIC));
    batch.clear();
    if (stopping) break;
  }
  std::string error;
  file_.sync(error);
  file_.close();
  std::lock_guard lock(status_mutex_);
  status_.recording = false;
}

}  // namespace mwd::daemon
