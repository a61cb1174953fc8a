// The two real-time threads of mwdd.
//   acquisition: runs the tool link and pushes every complete frame into a
//                bounded lock-free SPSC ring; it never blocks on the ring
//                (a full ring is a counted drop).
//   processing:  pops frames, runs core::FrameProcessor (survey, correction,
//                sweep, refit), and formats the output lines (SURVEY, SWEEP,
//                FIT) into a second SPSC ring read by the I/O loop.
// The I/O loop talks to the processing thread only through rings, an
// eventfd and a mutex-guarded slot for a new fit (rare). The acquisition
// thread wakes the processing thread through a condition variable, and only
// when it is actually asleep: a busy consumer costs the producer no system call.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "core/calibration.hpp"
#include "core/frame_processor.hpp"
#include "core/tool_calibration.hpp"
#include "daemon/base/snapshot.hpp"
#include "daemon/display_protocol.hpp"
#include "daemon/fit_state.hpp"
#include "daemon/frame_stage.hpp"
#include "daemon/raw_average.hpp"
#include "daemon/recorder.hpp"
#include "daemon/spsc_ring.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::daemon {

struct PipelineConfig {
  std::size_t ring_frames = 4096;   // acquisition -> processing
  std::size_t output_lines = 2048;  // processing -> I/O loop (2 MiB of 1 KiB lines)
  int link_max_wait_ms = 50;        // bound on one link poll (keeps stop and watchdog prompt)
  bool replay = false;              // the link plays a recording: SURVEY lines say "replay":true
  // The calibration in force: a file's, or the inline keys' order-0 one.
  ToolCalibration calibration = order_zero_calibration(SensorCalibration{});
  ProcessorConfig processor;
};

class Pipeline final : private LineSink {
 public:
  Pipeline(const PipelineConfig& config, std::unique_ptr<drivers::ToolLink> link);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Before start(): a fit loaded from the state directory.
  InstallResult restore(const FitState& state);
  // Opens the link (a failure is reported but not fatal: the link retries) and starts both threads.
  void start();
  void stop() noexcept;  // joins; idempotent

  // The I/O loop's side.
  SpscRing<OutputLine>& output() noexcept { return output_; }
  int output_eventfd() const noexcept { return output_efd_; }
  void calibrate(double reference_azimuth_deg) noexcept;  // known azimuth for the next sweep
  // A station survey on a coming frame (NaN: no depth; force: asked for a
  // moving tool, which a recording keeps); false when 64 are already waiting.
  bool request_survey(double md_m, bool force = false) noexcept;
  // The raw counts averaged over the next `seconds` of frames, sent as an
  // AVERAGE line (daemon/raw_average.hpp); false when 4 are already waiting.
  bool request_average(double seconds, std::uint64_t request_id = 0) noexcept;
  // Before start(): every frame and command also goes to this recorder
  // (nullptr: none). The recorder outlives the pipeline's threads.
  void set_recorder(Recorder* recorder) noexcept { recorder_ = recorder; }
  // Station surveys taken by the processing thread, for the I/O loop to log.
  SpscRing<StationSurvey>& station_surveys() noexcept { return surveys_; }
  // How promptly output must reach the I/O loop. per_frame: a client takes
  // every frame (latency matters), both threads are woken for each. With
  // only throttled clients (mwdctl watch, 5 Hz), the processing thread
  // takes frames in batches (see acquisition_loop()) of half the fastest
  // client's period, 50 to 100 ms, and wakes the I/O loop once per batch
  // (per_batch). With none, batches of up to kIdleBatchNs, no SURVEY or
  // SWEEP lines, and the I/O loop is woken only for a FIT, VECTOR or
  // station survey.
  enum class OutputWakeups : std::uint8_t { none, per_batch, per_frame };
  struct OutputPlan {
    OutputWakeups wakeups = OutputWakeups::per_frame;
    std::int64_t batch_ns = kIdleBatchNs;  // the processing thread's longest sleep
  };
  // Clients throttled to this rate or less are served per batch: a batch
  // delays their lines by at most half their period.
  static constexpr double kBatchedClientMaxHz = 10.0;
  static constexpr std::int64_t kIdleBatchNs = 100'000'000;  // no client (also the heartbeat)
  void set_output_plan(OutputPlan plan) noexcept {
    batch_ns_ = plan.batch_ns;
    output_wakeups_ = plan.wakeups;
  }
  // The plan for this many display clients, the fastest taking max_rate_hz
  // SURVEY lines a second (infinity: one is not throttled).
  static constexpr OutputPlan output_plan_for(std::size_t clients, double max_rate_hz) noexcept {
    if (max_rate_hz > kBatchedClientMaxHz) return {OutputWakeups::per_frame, kIdleBatchNs};
    if (clients == 0) return {OutputWakeups::none, kIdleBatchNs};
    const double half_period_ns = 0.5e9 / max_rate_hz;  // max_rate_hz > 0: a client is throttled
    return {OutputWakeups::per_batch, half_period_ns >= static_cast<double>(kIdleBatchNs)
                                          ? kIdleBatchNs
                                          : static_cast<std::int64_t>(half_period_ns)};
  }
  std::optional<FitState> take_new_fit();                          // a fit accepted since the last call
  Snapshot snapshot() const noexcept { return snapshot_.read(); }  // the latest frame, consistent
  bool link_up() const {
    std::lock_guard lock(link_mutex_);
    return link_state_ == drivers::LinkState::up;
  }
  void fill_status(StatusReport& report) const;
  const std::string& link_description() const noexcept { return link_description_; }  // set at construction
  // Incremented by each thread's loop; the watchdog checks they move.
  std::uint64_t acquisition_heartbeat() const noexcept { return acq_beat_.load(std::memory_order_relaxed); }
  std::uint64_t processing_heartbeat() const noexcept { return proc_beat_.load(std::memory_order_relaxed); }

 private:
  void acquisition_loop() noexcept;
  void processing_loop() noexcept;
  void process(const drivers::RawFrame& raw) noexcept;
  void record(const record::Record& r) noexcept;
  void average(const drivers::RawFrame& f, bool usable) noexcept;
  void wake_processing() noexcept;  // any thread
  // LineSink: a line of the frame being processed, into the output ring.
  void line(LineClass cls, std::int64_t mono_ns, LineSink::Format format, const void* ctx) noexcept override;

  struct SurveyRequest {
    double md_m;
    bool force;
  };

  PipelineConfig config_;
  std::unique_ptr<drivers::ToolLink> link_;
  FrameStage stage_;
  Recorder* recorder_ = nullptr;
  // Calibrations applied since the last frame, recorded before the next one.
  std::array<double, 16> pending_calibration_values_{};
  std::size_t pending_calibrations_ = 0;
  SpscRing<drivers::RawFrame> frames_;
  SpscRing<OutputLine> output_;
  SpscRing<double> calibrations_;
  SpscRing<SurveyRequest> survey_requests_;
  SpscRing<StationSurvey> surveys_;
  // The processing thread's sleep (see wake_processing()); both flags under wake_mutex_.
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool wake_pending_ = false;   // a wake-up asked for since the thread last looked
  bool proc_sleeping_ = false;  // the thread is waiting on wake_cv_
  int output_efd_ = -1;
  std::atomic<bool> stop_acquisition_{false};
  std::atomic<bool> stop_{false};  // processing: set once acquisition has ended, so no frame is left behind
  std::thread acq_thread_, proc_thread_;
  bool started_ = false;

  // Counters (written by one thread each, read by the I/O loop).
  std::atomic<std::uint64_t> acq_beat_{0}, proc_beat_{0};
  std::atomic<std::uint64_t> ring_drops_{0}, output_drops_{0}, processed_{0}, bad_surveys_{0};
  std::atomic<std::uint64_t> fits_installed_{0}, fits_refused_{0};
  std::atomic<bool> has_fit_{false}, fit_stale_{false};
  std::atomic<OutputWakeups> output_wakeups_{OutputWakeups::per_frame};
  std::atomic<std::int64_t> batch_ns_{kIdleBatchNs};
  // At a stop, the time the last (pipelined) reply gets: more than one poll
  // period of the slowest pipelined link (20 Hz).
  static constexpr int kLastReplyWaitMs = 250;
  std::size_t batch_wake_frames_ = 256;  // or at most this many frames waiting
  // A FIT, VECTOR or station survey was queued: wake the I/O loop even when
  // it is not woken per frame (processing thread only).
  bool wake_output_now_ = false;
  std::atomic<int> sectors_filled_{0};
  mutable std::mutex link_mutex_;  // guards the copies of link state below
  drivers::LinkCounters link_counters_{};
  drivers::LinkState link_state_ = drivers::LinkState::closed;
  std::string link_error_;
  std::string link_description_;

  struct AverageRequest {
    double seconds = 0.0;
    std::uint64_t id = 0;
  };
  SpscRing<AverageRequest> average_requests_{4};  // I/O loop -> processing
  RawAverager averager_;                          // processing thread only
  SnapshotCell snapshot_;
  std::mutex fit_mutex_;
  std::optional<FitState> new_fit_;
};

}  // namespace mwd::daemon
