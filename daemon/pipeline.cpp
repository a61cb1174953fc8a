#include "daemon/pipeline.hpp"

#include <linux/futex.h>
#include <sys/eventfd.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "daemon/log.hpp"

namespace mwd::daemon {

namespace {

void signal_eventfd(int fd) noexcept {
  const std::uint64_t one = 1;
  ssize_t unused = ::write(fd, &one, sizeof one);  // EAGAIN means it is already signalled
  (void)unused;
}

void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected, std::int64_t timeout_ns) noexcept {
  const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
  // Returns at once (EAGAIN) if word is no longer `expected`.
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, expected, &ts, nullptr, 0);
}

void futex_wake(std::atomic<std::uint32_t>& word) noexcept {
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
}

static_assert(std::atomic<std::uint32_t>::is_always_lock_free && sizeof(std::atomic<std::uint32_t>) == 4);

int make_eventfd() {
  const int fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  return fd;
}

}  // namespace

Pipeline::Pipeline(const PipelineConfig& config, std::unique_ptr<drivers::ToolLink> link)
    : config_(config),
      link_(std::move(link)),
      processor_(config_.processor),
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
  if (state.vector) processor_.restore_vector(*state.vector);
  const InstallResult r = processor_.restore(state.fit);
  has_fit_ = processor_.compensator().has_fit();
  return r;
}

void Pipeline::start() {
  if (started_) return;
  std::string error;
  if (!link_->open(error)) log::warning("tool link " + link_description_ + ": " + error + "; retrying");
  started_ = true;
  proc_thread_ = std::thread([this] { processing_loop(); });
  acq_thread_ = std::thread([this] { acquisition_loop(); });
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

bool Pipeline::request_survey(double md_m) noexcept {
  if (!survey_requests_.push(md_m)) return false;
  wake_processing();
  return true;
}

void Pipeline::calibrate(double reference_azimuth_deg) noexcept {
  calibrations_.push(reference_azimuth_deg);
  wake_processing();
}

// The producer half of the sleep handshake: the caller has published its
// data (ring commit, a release store); the fence orders that before reading
// the flag, pairing with the fence in processing_loop() between setting the
// flag and re-checking the rings. Either the sleeper sees the data, or this
// sees the flag. The exchange makes one waker per sleep.
void Pipeline::wake_processing() noexcept {
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (proc_sleeping_.load(std::memory_order_relaxed) == 1 && proc_sleeping_.exchange(0) == 1)
    futex_wake(proc_sleeping_);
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
}

void Pipeline::acquisition_loop() noexcept {
  std::array<drivers::RawFrame, 256> batch;
  std::uint64_t polls = 0;
  while (true) {
    acq_beat_.fetch_add(1, std::memory_order_relaxed);
    const bool last = stop_acquisition_.load(std::memory_order_relaxed);
    // At the stop, the sample still on its way (a pipelined reply) is taken too.
    const std::size_t n = last ? link_->finish_in_flight(batch, kLastReplyWaitMs)
                               : link_->poll(batch, config_.link_max_wait_ms);
    std::size_t pushed = 0;
    for (std::size_t i = 0; i < n; ++i) pushed += frames_.push(batch[i]);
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
        log::limited(s == drivers::LinkState::up ? log::Level::notice : log::Level::warning, "link-state",
                     std::string("tool link ") + link_description_ + ": " + drivers::to_string(s) +
                         (e.empty() ? "" : " (" + e + ")"));
      }
      link_state_ = s;
      link_error_ = std::move(e);
    }
    if (last) break;
  }
}

namespace {
struct SurveyCtx {
  const ProcessedFrame* p;
  std::uint64_t fit_id;
};
struct FitCtx {
  const FrameProcessor* proc;
  FitEvent event;
  std::int64_t utc_ns;
};
struct VectorCtx {
  const FrameProcessor* proc;
  VectorEvent event;
  std::int64_t utc_ns;
};
struct SweepCtx {
  const ProcessedFrame* p;
  std::uint64_t mask, samples;
};
}  // namespace

void Pipeline::emit(LineClass cls, std::int64_t mono_ns, std::size_t (*format)(void*, char*, std::size_t),
                    void* ctx) noexcept {
  OutputLine* line = output_.begin_write();
  if (!line) {
    output_drops_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::size_t len = format(ctx, line->text, OutputLine::kCapacity);
  if (len == 0) {
    log::limited(log::Level::error, "format", "an output line did not fit its buffer; not sent");
    return;
  }
  line->cls = cls;
  line->mono_ns = mono_ns;
  line->len = static_cast<std::uint16_t>(len);
  output_.commit_write();
}

void Pipeline::process(const drivers::RawFrame& raw) noexcept {
  Frame f;
  f.mono_ns = raw.mono_ns;
  f.utc_ns = raw.utc_ns;
  f.seq = raw.seq;
  f.g = config_.calibration.gravity(Eigen::Vector3d(raw.g[0], raw.g[1], raw.g[2]));
  f.h = config_.calibration.field(Eigen::Vector3d(raw.h[0], raw.h[1], raw.h[2]));
  const ProcessedFrame p = processor_.process(f);
  processed_.fetch_add(1, std::memory_order_relaxed);
  if (!p.survey.ok()) {
    bad_surveys_.fetch_add(1, std::memory_order_relaxed);
    log::limited(log::Level::warning, "bad-frame",
                 std::string("frame ") + std::to_string(raw.seq) + " rejected: " + to_string(p.survey.status));
  }

  // SURVEY and SWEEP lines only go to the clients connected when they are
  // made: with none, they are not made at all.
  const bool clients = output_wakeups_.load(std::memory_order_relaxed) != OutputWakeups::none;
  SurveyCtx sc{&p, processor_.compensator().fit().id};
  if (clients)
    emit(LineClass::survey, f.mono_ns,
         [](void* c, char* b, std::size_t n) {
           auto* s = static_cast<SurveyCtx*>(c);
           return format_survey(*s->p, s->fit_id, b, n);
         },
         &sc);
  if (p.sectors_filled != last_filled_ || is_restart(p.sweep_event) || p.sweep_event == SweepEvent::complete) {
    last_filled_ = p.sectors_filled;
    if (clients) {
      SweepCtx w{&p, processor_.collector().filled_mask(), processor_.collector().samples()};
      emit(LineClass::sweep, f.mono_ns,
           [](void* c, char* b, std::size_t n) {
             auto* s = static_cast<SweepCtx*>(c);
             return format_sweep(*s->p, s->mask, s->samples, b, n);
           },
           &w);
    }
  }
  if (p.fit_event != FitEvent::none) {
    FitCtx fc{&processor_, p.fit_event, f.utc_ns};
    emit(LineClass::fit, f.mono_ns,
         [](void* c, char* b, std::size_t n) {
           auto* s = static_cast<FitCtx*>(c);
           return format_fit(*s->proc, s->event, s->utc_ns, b, n);
         },
         &fc);
    wake_output_now_ = true;
    if (p.fit_event == FitEvent::installed) {
      fits_installed_.fetch_add(1, std::memory_order_relaxed);
      // Rare (once a sweep): the allocation here is off the per-frame path.
      try {
        FitState st;
        st.fit = processor_.compensator().fit();
        const auto sectors = processor_.last_sweep().sectors_view();
        st.sectors.assign(sectors.begin(), sectors.end());
        if (const VectorTracker* v = processor_.vector(); v && v->solution().valid) st.vector = v->solution();
        std::lock_guard lock(fit_mutex_);
        new_fit_ = std::move(st);
      } catch (...) {
        log::limited(log::Level::error, "fit-handoff", "could not hand the new fit to the state store");
      }
    } else {
      fits_refused_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  if (p.vector_event != VectorEvent::none) {
    VectorCtx vctx{&processor_, p.vector_event, f.utc_ns};
    emit(LineClass::vector, f.mono_ns,
         [](void* c, char* b, std::size_t n) {
           auto* s = static_cast<VectorCtx*>(c);
           return format_vector(*s->proc, s->event, s->utc_ns, b, n);
         },
         &vctx);
    wake_output_now_ = true;  // rare and worth seeing at once
  }
  if (p.station_survey) {
    // The I/O loop logs it (fsync) and then announces it: a survey is
    // acknowledged only once it is on disk.
    if (!surveys_.push(processor_.last_station_survey()))
      log::limited(log::Level::error, "survey-queue", "station survey queue full: a survey was not logged");
    wake_output_now_ = true;
  }
  publish_snapshot(p);
  has_fit_.store(p.correction.has_fit, std::memory_order_relaxed);
  fit_stale_.store(p.correction.stale, std::memory_order_relaxed);
  sectors_filled_.store(p.sectors_filled, std::memory_order_relaxed);
}

void Pipeline::publish_snapshot(const ProcessedFrame& p) noexcept {
  Snapshot s;
  s.seq = p.frame.seq;
  s.frames = processed_.load(std::memory_order_relaxed);
  s.mono_ns = p.frame.mono_ns;
  s.utc_ns = p.frame.utc_ns;
  s.valid = p.survey.ok();
  s.azimuth_defined = p.survey.ok() && p.survey.azimuth_defined;
  s.inclination_deg = p.survey.inclination_deg;
  s.azimuth_raw_deg = p.survey.azimuth_deg;
  s.azimuth_raw_true_deg = p.azimuth_raw_true_deg;
  s.azimuth_raw_grid_deg = p.azimuth_raw_grid_deg;
  s.azimuth_deg = p.correction.azimuth_deg;
  s.azimuth_true_deg = p.azimuth_true_deg;
  s.azimuth_grid_deg = p.azimuth_grid_deg;
  s.toolface_deg = p.survey.toolface_deg;
  s.toolface_magnetic = p.survey.toolface_kind == ToolfaceKind::magnetic;
  s.gravity_toolface_deg = p.survey.gravity_toolface_deg;
  s.magnetic_toolface_deg = p.survey.magnetic_toolface_deg;
  s.total_gravity = p.survey.total_gravity;
  s.total_field = p.survey.total_field;
  s.dip_deg = p.survey.dip_deg;
  s.has_fit = p.correction.has_fit;
  s.fit_stale = p.correction.has_fit && p.correction.stale;
  s.fit_id = p.correction.has_fit ? processor_.compensator().fit().id : 0;
  s.fit_residual_rms_deg = p.correction.has_fit ? processor_.compensator().fit().residual_after_rms_deg : 0.0;
  s.sectors_filled = p.sectors_filled;
  s.sectors = p.sectors;
  s.has_vector = p.has_vector && p.vector_survey.ok();
  s.azimuth_vector_deg = p.vector_survey.azimuth_deg;
  s.azimuth_vector_true_deg = p.azimuth_vector_true_deg;
  s.azimuth_vector_grid_deg = p.azimuth_vector_grid_deg;
  s.qc_gravity_fail = p.qc.gravity.checked && !p.qc.gravity.pass;
  s.qc_field_fail = p.qc.field.checked && !p.qc.field.pass;
  s.qc_dip_fail = p.qc.dip.checked && !p.qc.dip.pass;
  s.station_surveys = processor_.station_surveys();
  s.still_s = processor_.still_seconds();
  snapshot_.publish(s);
}

void Pipeline::processing_loop() noexcept {
  while (true) {
    proc_beat_.fetch_add(1, std::memory_order_relaxed);
    while (const double* az = calibrations_.begin_read()) {
      processor_.give_reference(*az);
      calibrations_.commit_read();
    }
    std::size_t n = 0;
    const OutputWakeups wakeups = output_wakeups_.load(std::memory_order_relaxed);
    const bool wake = wakeups == OutputWakeups::per_frame;
    while (const drivers::RawFrame* f = frames_.begin_read()) {
      // One requested survey per frame: each request gets its own survey.
      if (!processor_.survey_pending()) {
        if (const double* md = survey_requests_.begin_read()) {
          processor_.request_survey(*md);
          survey_requests_.commit_read();
        }
      }
      process(*f);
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
    proc_sleeping_.store(1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_seq_cst);
    // Survey requests wait for frames, so they are no reason to stay awake.
    if (frames_.size() == 0 && calibrations_.size() == 0 && !stop_.load(std::memory_order_relaxed))
      futex_wait(proc_sleeping_, 1, batch_ns_.load(std::memory_order_relaxed));
    proc_sleeping_.store(0, std::memory_order_relaxed);
  }
  signal_eventfd(output_efd_);
}

}  // namespace mwd::daemon
