// mwdd's recorder: every frame as the link delivered it, every command that
// changed processing and every link state change, written to a set of
// recording files (docs/recording.md) under the state directory, so that a
// run can be replayed through the same processing (`mwdctl replay`).
//
// The per-frame cost is one copy into a lock-free ring. A writer thread of
// its own takes the ring's contents once per flush interval (1 s), writes
// them as one compressed block and syncs it, so a power loss costs about a
// second of recording. The set is kept under a size cap and above a
// free-space floor by deleting its oldest files. When the disk is full or a
// write fails, recording stops with one warning (the records are counted as
// lost, and the file says so where recording resumes) and is tried again
// every few seconds; nothing else in mwdd waits for it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/record_config.hpp"
#include "daemon/recorder_status.hpp"
#include "daemon/spsc_ring.hpp"
#include "record/recording_file.hpp"
#include "record/recording_format.hpp"

namespace mwd::daemon {

// What every file's header says about the run.
struct RecordingRun {
  std::string release;
  std::string config_path;
  std::string config_toml;  // the resolved configuration (DaemonConfig::resolved_toml)
  std::string link;         // the link's description
  std::string calibration;  // the calibration file's text (DaemonConfig::calibration_file_text; empty: inline)
};

class Recorder {
 public:
  Recorder(const RecordConfig& config, std::string directory, RecordingRun run);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // The state the run starts from (a saved fit, as serialize_fit_state
  // text, or empty; the next survey id), with at_run_start, before start();
  // then by the I/O loop as fits are installed and surveys logged, for the
  // headers of later files.
  void set_start_state(std::string fit_state, std::uint64_t next_survey_id, bool at_run_start);
  void start();
  void stop() noexcept;  // writes what is queued, then joins; idempotent

  // The processing thread (frames and commands, in processing order).
  bool push(const record::Record& r) noexcept;
  // The acquisition thread (link state changes).
  bool push_link(const record::Record& r) noexcept;

  RecorderStatus status() const;

 private:
  void writer_loop() noexcept;
  void write_batch(std::vector<record::Record>& batch, std::int64_t now_mono_ns) noexcept;
  bool ensure_file(std::int64_t now_mono_ns, std::string& error);
  std::string header_json(std::int64_t created_utc_ns) const;
  void enforce_limits() noexcept;  // size cap and free-space floor
  bool below_free_floor() const noexcept;
  void failed(const std::string& error) noexcept;

  RecordConfig config_;
  std::string directory_;
  RecordingRun run_;
  std::string run_id_;
  SpscRing<record::Record> queue_;
  SpscRing<record::Record> link_queue_;
  std::atomic<std::uint64_t> queue_lost_{0};

  std::thread thread_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool started_ = false;

  // Writer thread only (status_mutex_ guards what status() reads).
  record::RecordingFileWriter file_;
  std::uint32_t file_index_ = 0;
  std::int64_t file_opened_mono_ns_ = 0;
  std::int64_t retry_after_mono_ns_ = 0;
  std::uint64_t lost_unrecorded_ = 0;  // to announce in the next block written
  std::uint64_t last_frame_seq_ = 0;   // the last frame taken from the queue
  bool have_frame_seq_ = false;
  std::string block_;
  mutable std::mutex status_mutex_;
  RecorderStatus status_;
  std::string run_fit_state_;  // the state the run started from (its first file)
  std::uint64_t run_next_survey_id_ = 1;
  std::string start_fit_state_;  // the latest, for the header of a later file
  std::uint64_t start_next_survey_id_ = 1;
};

}  // namespace mwd::daemon
