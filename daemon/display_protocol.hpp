// The display socket's protocol: newline-delimited JSON, one object per
// line with a "class" (VERSION, SURVEY, FIT, VECTOR, SWEEP, STATUS, STATION,
// ERROR), after
// gpsd's model. docs/display-protocol.md is the reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/frame_processor.hpp"
#include "core/tool_calibration.hpp"
#include "daemon/recorder_status.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::daemon {

inline constexpr int kProtoMajor = 1;
// 1.1: vector model, QC, VECTOR and STATION lines; 1.2: state, surveys; 1.3: average, the calibration
inline constexpr int kProtoMinor = 3;

enum class LineClass : std::uint8_t { version, survey, fit, sweep, status, error, vector, station, average };

// One formatted line as it travels from the processing thread to the I/O loop.
struct OutputLine {
  static constexpr std::size_t kCapacity = 1024;  // a SURVEY line is about 450 bytes, a FIT line at order 6 under 900
  LineClass cls = LineClass::survey;
  std::int64_t mono_ns = 0;  // the frame's sample time (for latency and throttling)
  std::uint16_t len = 0;
  char text[kCapacity];
};

// The calibration in force, and what it said of the last frame.
struct CalibrationStatus {
  std::string id;
  bool from_file = false;   // a calibration file; else the inline keys of mwdd.toml
  std::string serial;       // file only
  std::string valid_until;  // file only
  double reference_temp_c = 0.0;
  double temp_min_c = 0.0;  // file only
  double temp_max_c = 0.0;
  bool has_frame = false;  // a frame has been calibrated: last is meaningful
  CalibrationQc last;
};
CalibrationStatus calibration_status(const ToolCalibration& c);

// Everything a STATUS line reports.
struct StatusReport {
  std::int64_t utc_ns = 0;
  double uptime_s = 0.0;
  std::string link_description;
  drivers::LinkState link_state = drivers::LinkState::closed;
  std::string link_error;
  drivers::LinkCounters link;
  std::uint64_t frames_processed = 0;
  std::uint64_t bad_frames = 0;    // surveys rejected (NaN, zero vectors)
  std::uint64_t ring_drops = 0;    // acquisition ring full
  std::uint64_t output_drops = 0;  // output queue full (lines not sent)
  std::uint64_t fits_installed = 0;
  std::uint64_t fits_refused = 0;
  std::uint64_t clients = 0;
  std::uint64_t clients_dropped = 0;  // outbound buffer full
  std::uint64_t bad_commands = 0;
  bool has_fit = false;
  bool fit_stale = false;
  int sectors_filled = 0;
  int sectors = 0;
  // The state directory: false while saving the fit or the survey log fails.
  bool state_writable = true;
  std::uint64_t fit_save_errors = 0;  // failed attempts to save the fit
  std::uint64_t surveys_refused = 0;  // station surveys not logged
  RecorderStatus record;              // enabled false: recording is off
  bool replay = false;                // mode "replay": the frames come from a recording
  CalibrationStatus calibration;
};

// Extra survey flags decided outside the core.
struct SurveyContext {
  bool data_stale = false;
};

// A STATUS line's buffer: STATUS is formatted in the I/O loop, never through
// the output ring, and with the link's and the recorder's errors and the
// calibration it runs past a ring line's kilobyte.
inline constexpr std::size_t kStatusLineCapacity = 2048;

// Each returns the line length (ending in '\n'), or 0 if it did not fit.
std::size_t format_version(char* buf, std::size_t cap, std::string_view release);
std::size_t format_survey(const ProcessedFrame& p, std::uint64_t fit_id, char* buf, std::size_t cap) noexcept;
std::size_t format_fit(const FrameProcessor& processor, FitEvent event, std::int64_t utc_ns, char* buf,
                       std::size_t cap) noexcept;
// A vector model solve at the end of a sweep (installed, weak or failed).
std::size_t format_vector(const FrameProcessor& processor, VectorEvent event, std::int64_t utc_ns, char* buf,
                          std::size_t cap) noexcept;
std::size_t format_sweep(const ProcessedFrame& p, std::uint64_t filled_mask, std::uint64_t samples, char* buf,
                         std::size_t cap) noexcept;
std::size_t format_status(const StatusReport& s, char* buf, std::size_t cap) noexcept;
std::size_t format_error(std::string_view message, std::string_view detail, char* buf, std::size_t cap) noexcept;

// Marks a line as replayed data ([link] kind = "replay"): `"replay":true` as
// its last member. Returns the new length (len unchanged when it does not fit).
std::size_t mark_replay(char* line, std::size_t len, std::size_t cap) noexcept;

}  // namespace mwd::daemon
