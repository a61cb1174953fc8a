// `mwdctl replay`'s engine: the records of a recording through the same
// FrameStage the daemon runs, in the recording's own time and order, with
// the commands applied where they were applied live. Single-threaded and
// free of clocks, so one recording and configuration always give the same
// output.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/station_survey.hpp"
#include "daemon/daemon_config.hpp"
#include "daemon/fit_state.hpp"
#include "daemon/frame_stage.hpp"
#include "record/recording_format.hpp"

namespace mwd::daemon {

struct ReplayStart {
  std::optional<FitState> fit;  // the fit (and vector solution) restored at the start
  std::uint64_t next_survey_id = 1;
};

// A station: consecutive complete sweeps at one inclination and azimuth
// ([station] tolerances). The spreads are the range of the raw azimuth over
// the frames of its sweeps, and of the compensated azimuth over those of
// them that had a correction.
struct ReplayStation {
  std::uint64_t first_seq = 0, last_seq = 0;
  std::int64_t first_utc_ns = 0;
  std::uint64_t frames = 0, sweeps = 0;
  double inclination_deg = 0.0;
  double raw_spread_deg = 0.0;
  double corrected_spread_deg = 0.0;              // over its corrected frames (NaN: none was corrected)
  CorrectionModel model = CorrectionModel::none;  // the correction at its last frame
};

struct ReplaySummary {
  std::uint64_t frames = 0;
  std::uint64_t bad_frames = 0;
  std::uint64_t gaps = 0;                            // seq jumps, or intervals over 1.5 sample periods
  std::uint64_t frames_missing = 0;                  // frames the jumps skipped
  std::uint64_t lost_records = 0;                    // recorded as lost before reaching the file
  std::map<std::string, std::uint64_t> link_events;  // by state
  std::map<std::string, std::uint64_t> fits;         // by fit event
  std::map<std::string, std::uint64_t> vectors;      // by vector event
  std::uint64_t commands_calibrate = 0, commands_survey = 0;
  std::uint64_t surveys = 0, qc_failures = 0;
  std::int64_t first_utc_ns = 0, last_utc_ns = 0;
  std::vector<ReplayStation> stations;
};

class ReplayRunner final : private LineSink {
 public:
  // What the replay prints: each line (the same text a display client
  // gets), and each station survey (its STATION line is also a line).
  struct Output {
    std::function<void(LineClass, std::string_view)> line;
    std::function<void(const StationSurvey&)> station;
  };
  struct Window {
    std::optional<std::int64_t> from_utc_ns, to_utc_ns;  // frames outside are processed, not printed
  };

  ReplayRunner(const DaemonConfig& config, const ReplayStart& start, Window window, bool live_lines, Output output);

  void set_window(Window window) noexcept { window_ = window; }
  // False once past the window's end (the caller may stop feeding).
  bool feed(const record::Record& r);
  // Ends the run: the last station's figures, the final STATUS line.
  void finish();

  const ReplaySummary& summary() const noexcept { return summary_; }
  // STATUS at the end, as the daemon would report it (wall-clock members from the recording).
  StatusReport status(std::string_view link_description) const;
  // The latest frame as the PLC register map reads it.
  Snapshot last_snapshot() const noexcept { return stage_.snapshot(summary_.frames); }
  const FrameStage& stage() const noexcept { return stage_; }

 private:
  void line(LineClass cls, std::int64_t mono_ns, LineSink::Format format, const void* ctx) noexcept override;
  void process_frame(const drivers::RawFrame& f);
  void track_station(const ProcessedFrame& p);
  void close_station();
  bool printing() const noexcept { return printing_; }

  const DaemonConfig& config_;
  FrameStage stage_;
  Window window_;
  bool live_lines_;
  Output output_;
  bool printing_ = true;
  bool past_end_ = false;
  std::uint64_t next_survey_id_;
  std::optional<std::uint64_t> last_seq_;
  std::int64_t last_mono_ns_ = 0;
  static constexpr std::size_t kPeriodSamples = 33;
  std::vector<std::int64_t> intervals_;
  std::int64_t period_ns_ = 0;  // the link's sample period (0: not yet known)
  ReplaySummary summary_;
  drivers::LinkState link_state_ = drivers::LinkState::up;
  std::uint64_t fits_installed_ = 0, fits_refused_ = 0;
  // The open sweep's azimuth range and the station it belongs to.
  struct Range {
    double ref = 0.0, lo = 0.0, hi = 0.0;
    bool any = false;
    std::uint64_t n = 0;
    void add(double az) noexcept;
    void merge(const Range& o) noexcept;
    double spread() const noexcept { return any ? hi - lo : 0.0; }
  };
  Range sweep_raw_, sweep_corrected_;
  Range station_raw_, station_corrected_;
  std::optional<ReplayStation> station_;
  double station_azimuth_deg_ = 0.0;
  char buf_[OutputLine::kCapacity];
};

}  // namespace mwd::daemon
