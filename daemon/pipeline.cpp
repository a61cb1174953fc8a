#include "daemon/pipeline.hpp"

#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "daemon/base/log.hpp"

namespace mwd::daemon {

namespace {

void signal_eventfd(int fd) noexcept {
  const std::uint64_t one = 1;
  ssize_t unused = ::write(fd, &one, sizeof one);  // EAGAIN means it is already signalled
  (void)unused;
}

int make_eventfd() {
  const int fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  return fd;
}

}  // namespace

Pipeline::Pipeline(const PipelineConfig& config, std::unique_ptr<drivers::ToolLink> link)
    : config_(config),
      link_(std::move(link)),
      stage_(config_.calibration, config_.processor),
      frames_(config_.ring_frames),
      output_(config_.output_lines),
      calibrations_(16),
      survey_requests_(64),
      surveys_(64),
      output_efd_(make_eventfd()) {
  if (!link_) throw std::invalid_argument("pipeline needs a tool link");
  link_description_ = link_->describe();
  batch_wake_frames_ = std::max<std::size_t>(1, std::min<std::size_t>(256, frames_.capacity() / 4));
}

Pipeline::~Pipeline() {
  stop();
  ::close(output_efd_);
}

InstallResult Pipeline::restore(const FitState& state) {
  if (state.vector) stage_.processor().restore_vector(*state.vector);
  const InstallResult r = stage_.processor().restore(state.fit);
  has_fit_ = stage_.processor().compensator().has_fit();
  return r;
}

void Pipeline::start() {
  if (started_) return;
  std::string error;
  if (!link_->open(error)) log::warning("tool link " + link_description_ + ": " + error + "; retrying");
  started_ = true;
  // Named for top -H and the benchmark's per-thread figures.
  proc_thread_ = std::thread([this] {
    ::pthread_setname_np(::pthread_self(), "mwdd-process");
    processing_loop();
  });
  acq_thread_ = std::thread([this] {
    ::pthread_setname_np(::pthread_self(), "mwdd-acquire");
    acquisition_loop();
  });
}

void Pipeline::stop() noexcept {
  if (!started_) return;
  stop_acquisition_ = true;
  if (acq_thread_.joinable()) acq_thread_.join();
  stop_ = true;
  wake_processing();
  if (proc_thread_.joinable()) proc_thread_.join();
  link_->close();
  started_ = false;
}

bool Pipeline::request_survey(double md_m, bool force) noexcept {
  if (!survey_requests_.push(SurveyRequest{md_m, force})) return false;
  wake_processing();
  return true;
}

bool Pipeline::request_average(double seconds, std::uint64_t request_id) noexcept {
  if (!average_requests_.push(AverageRequest{seconds, request_id})) return false;
  wake_processing();
  return true;
}

void Pipeline::calibrate(double reference_azimuth_deg) noexcept {
  calibrations_.push(reference_azimuth_deg);
  wake_processing();
}

// The producer half of the sleep handshake (any thread; the consumer half
// is at the end of processing_loop()). A mutex and a condition variable:
// bench/daemon/handoff_bench measured them against a hand-written flag and
// futex at the rates that matter (100 Hz and 1 kHz, one hand-off per frame)
// and found no cost that the machine's noise does not swamp (about 41 against
// 48 us of CPU per hand-off at 100 Hz), so the standard pair, which
// ThreadSanitizer understands, replaces the futex. The caller has published
// its data (a ring commit) before it takes the mutex; the consumer looks at
// the rings under the same mutex before it waits, and the wait releases the
// mutex atomically. So either the consumer's look comes after this and sees
// the data, or the consumer is already waiting when this finds it asleep and
// notifies it. Only a sleeping consumer is notified: a busy one costs the
// producer a lock and an unlock, no system call.
void Pipeline::wake_processing() noexcept {
  bool sleeping = false;
  {
    std::lock_guard lock(wake_mutex_);
    wake_pending_ = true;
    sleeping = proc_sleeping_;
  }
  if (sleeping) wake_cv_.notify_one();
}

std::optional<FitState> Pipeline::take_new_fit() {
  std::lock_guard lock(fit_mutex_);
  std::optional<FitState> out;
  out.swap(new_fit_);
  return out;
}

void Pipeline::fill_status(StatusReport& r) const {
  {
    std::lock_guard lock(link_mutex_);
    r.link = link_counters_;
    r.link_state = link_state_;
    r.link_error = link_error_;
    r.link_description = link_description_;
  }
  r.frames_processed = processed_.load();
  r.bad_frames = bad_surveys_.load();
  r.ring_drops = ring_drops_.load();
  r.output_drops = output_drops_.load();
  r.fits_installed = fits_installed_.load();
  r.fits_refused = fits_refused_.load();
  r.has_fit = has_fit_.load();
  r.fit_stale = fit_stale_.load();
  r.sectors_filled = sectors_filled_.load();
  r.sectors = config_.processor.sweep.sectors;
  r.calibration = calibration_status(config_.calibration);
  const Snapshot last = snapshot_.read();
  r.calibration.has_frame = last.frames > 0;
  r.calibration.last.temperature_known = last.temperature_known;
  r.calibration.last.temperature_c = last.temperature_c;
  r.calibration.last.out_of_range = last.calibration_out_of_range;
  r.calibration.last.expired = last.calibration_expired;
}

void Pipeline::acquisition_loop() noexcept {
  std::array<drivers::RawFrame, 256> batch;
  std::uint64_t polls = 0;
  std::uint64_t last_delivered_seq = 0;
  while (true) {
    acq_beat_.fetch_add(1, std::memory_order_relaxed);
    const bool last = stop_acquisition_.load(std::memory_order_relaxed);
    // At the stop, the sample still on its way (a pipelined reply) is taken too.
    const std::size_t n =
        last ? link_->finish_in_flight(batch, kLastReplyWaitMs) : link_->poll(batch, config_.link_max_wait_ms);
    std::size_t pushed = 0;
    for (std::size_t i = 0; i < n; ++i) pushed += frames_.push(batch[i]);
    if (n) last_delivered_seq = batch[n - 1].seq;
    if (pushed < n) ring_drops_.fetch_add(n - pushed, std::memory_order_relaxed);
    // With a display client taking every frame, each is handed over at once
    // (latency). Otherwise nobody waits on single frames: the processing
    // thread takes them in batches (its timeout, or a quarter ring), one
    // wake-up instead of one per frame; PLC and WITS values are then up to
    // batch_ns_ older (50 to 100 ms).
    if (pushed && (output_wakeups_.load(std::memory_order_relaxed) == OutputWakeups::per_frame ||
                   frames_.size() >= batch_wake_frames_))
      wake_processing();
    // Link state for STATUS: copied a few times a second, not per frame.
    if ((++polls & 15) == 0 || n == 0 || last) {
      const drivers::LinkCounters c = link_->counters();
      const drivers::LinkState s = link_->state();
      std::string e = link_->last_error();
      std::lock_guard lock(link_mutex_);
      link_counters_ = c;
      if (s != link_state_) {
        log::limited_format(s == drivers::LinkState::up ? log::Level::notice : log::Level::warning, "link-state",
                            [&](char* buf, std::size_t cap) noexcept {
                              const int len = std::snprintf(buf, cap, "tool link %s: %s%s%s%s",
                                                            link_description_.c_str(), drivers::to_string(s),
                                                            e.empty() ? "" : " (", e.c_str(), e.empty() ? "" : ")");
                              return len > 0 ? static_cast<std::size_t>(len) : std::size_t{0};
                            });
      }
      if (s != link_state_ && recorder_) {
        record::Record ev;
        ev.kind = record::RecordKind::link_state;
        ev.link_state = s;
        ev.after_seq = last_delivered_seq;
        recorder_->push_link(ev);
      }
      link_state_ = s;
      link_error_ = std::move(e);
    }
    if (last) break;
  }
}

void Pipeline::line(LineClass cls, std::int64_t mono_ns, LineSink::Format format, const void* ctx) noexcept {
  OutputLine* line = output_.begin_write();
  if (!line) {
    output_drops_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::size_t len = format(ctx, line->text, OutputLine::kCapacity);
  if (len && config_.replay && cls == LineClass::survey) len = mark_replay(line->text, len, OutputLine::kCapacity);
  if (len == 0) {
    log::limited(log::Level::error, "format", "an output line did not fit its buffer; not sent");
    return;
  }
  line->cls = cls;
  line->mono_ns = mono_ns;
  line->len = static_cast<std::uint16_t>(len);
  output_.commit_write();
  // A FIT or VECTOR line is rare and worth seeing at once.
  if (cls == LineClass::fit || cls == LineClass::vector) wake_output_now_ = true;
}

// A stand average (request_average()) takes the frames after the request.
void Pipeline::average(const drivers::RawFrame& f, bool usable) noexcept {
  if (!averager_.active()) {
    const AverageRequest* q = average_requests_.begin_read();
    if (!q) return;
    averager_.start(q->seconds, q->id);
    average_requests_.commit_read();
  }
  if (!averager_.add(f, usable)) return;
  emit(LineClass::average, f.mono_ns,
       [this](char* b, std::size_t n) noexcept { return format_average(averager_.result(), b, n); });
  wake_output_now_ = true;
}

void Pipeline::record(const record::Record& r) noexcept {
  if (recorder_) recorder_->push(r);
}

void Pipeline::process(const drivers::RawFrame& raw) noexcept {
  record(record::Record::of_frame(raw));
  // SURVEY and SWEEP lines only go to the clients connected when they are
  // made: with none, they are not made at all.
  const bool clients = output_wakeups_.load(std::memory_order_relaxed) != OutputWakeups::none;
  const ProcessedFrame& p = stage_.process(raw, clients, *this);
  const std::uint64_t frames = processed_.fetch_add(1, std::memory_order_relaxed) + 1;
  if (!p.survey.ok()) {
    bad_surveys_.fetch_add(1, std::memory_order_relaxed);
    log::limited_format(log::Level::warning, "bad-frame", [&](char* buf, std::size_t cap) noexcept {
      const int n = std::snprintf(buf, cap, "frame %llu rejected: %s", static_cast<unsigned long long>(raw.seq),
                                  to_string(p.survey.status));
      return n > 0 ? static_cast<std::size_t>(n) : std::size_t{0};
    });
  }
  const FrameProcessor& processor = stage_.processor();
  if (p.fit_event == FitEvent::installed) {
    fits_installed_.fetch_add(1, std::memory_order_relaxed);
    // Rare (once a sweep): the allocation here is off the per-frame path.
    try {
      FitState st;
      st.calibration_id = config_.calibration.id;
      st.fit = processor.compensator().fit();
      const auto sectors = processor.last_sweep().sectors_view();
      st.sectors.assign(sectors.begin(), sectors.end());
      if (const VectorTracker* v = processor.vector(); v && v->solution().valid) st.vector = v->solution();
      std::lock_guard lock(fit_mutex_);
      new_fit_ = std::move(st);
    } catch (...) {
      log::limited(log::Level::error, "fit-handoff", "could not hand the new fit to the state store");
    }
  } else if (p.fit_event != FitEvent::none) {
    fits_refused_.fetch_add(1, std::memory_order_relaxed);
  }
  if (p.station_survey) {
    // The I/O loop logs it (fsync) and then announces it: a survey is
    // acknowledged only once it is on disk.
    if (!surveys_.push(stage_.station_survey()))
      log::limited(log::Level::error, "survey-queue", "station survey queue full: a survey was not logged");
    wake_output_now_ = true;
  }
  snapshot_.publish(stage_.snapshot(frames));
  has_fit_.store(p.correction.has_fit, std::memory_order_relaxed);
  fit_stale_.store(p.correction.stale, std::memory_order_relaxed);
  sectors_filled_.store(p.sectors_filled, std::memory_order_relaxed);
}

void Pipeline::processing_loop() noexcept {
  while (true) {
    proc_beat_.fetch_add(1, std::memory_order_relaxed);
    while (const double* az = calibrations_.begin_read()) {
      stage_.processor().give_reference(*az);
      if (pending_calibrations_ < pending_calibration_values_.size()) {
        pending_calibration_values_[pending_calibrations_++] = *az;
      } else {
        record::Record lost;  // applied, but not recorded: the recording says so
        lost.kind = record::RecordKind::lost;
        lost.count = 1;
        record(lost);
      }
      calibrations_.commit_read();
    }
    std::size_t n = 0;
    const OutputWakeups wakeups = output_wakeups_.load(std::memory_order_relaxed);
    const bool wake = wakeups == OutputWakeups::per_frame;
    while (const drivers::RawFrame* f = frames_.begin_read()) {
      // A recording holds each command just before the frame it preceded.
      for (std::size_t i = 0; i < pending_calibrations_; ++i) {
        record::Record c;
        c.kind = record::RecordKind::calibrate;
        c.value = pending_calibration_values_[i];
        c.effective_seq = f->seq;
        record(c);
      }
      pending_calibrations_ = 0;
      // One requested survey per frame: each request gets its own survey.
      if (!stage_.processor().survey_pending()) {
        if (const SurveyRequest* q = survey_requests_.begin_read()) {
          stage_.processor().request_survey(q->md_m);
          record::Record c;
          c.kind = record::RecordKind::survey;
          c.value = q->md_m;
          c.force = q->force;
          c.effective_seq = f->seq;
          record(c);
          survey_requests_.commit_read();
        }
      }
      process(*f);
      average(*f, stage_.last().survey.ok());
      frames_.commit_read();
      if (++n == 512 && wake) {  // let the I/O loop start on a long burst
        signal_eventfd(output_efd_);
        n = 0;
      }
    }
    if ((n && wakeups != OutputWakeups::none) || wake_output_now_ || output_.size() > output_.capacity() / 2)
      signal_eventfd(output_efd_);
    wake_output_now_ = false;
    // Acquire: pairs with stop()'s store, made after the acquisition thread
    // (and so its last pushes) ended, so an empty ring here is really empty.
    if (stop_.load(std::memory_order_acquire) && frames_.size() == 0) break;
    // Sleep until woken, or for the batch (see acquisition_loop()), or 100 ms
    // for the heartbeat. See wake_processing().
    {
      std::unique_lock lock(wake_mutex_);
      // Survey requests wait for frames, so they are no reason to stay awake.
      if (!wake_pending_ && frames_.size() == 0 && calibrations_.size() == 0 &&
          !stop_.load(std::memory_order_relaxed)) {
        proc_sleeping_ = true;
        wake_cv_.wait_for(lock, std::chrono::nanoseconds(batch_ns_.load(std::memory_order_relaxed)),
                          [this] { return wake_pending_; });
        proc_sleeping_ = false;
      }
      wake_pending_ = false;
    }
  }
  signal_eventfd(output_efd_);
}

}  // namespace mwd::daemon
