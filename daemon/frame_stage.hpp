// One frame through mwdd's processing, without threads or clocks: the
// sensor calibration at the tool's temperature, core::FrameProcessor, and the display lines the frame
// makes (SURVEY, SWEEP, FIT, VECTOR), handed to a sink. The pipeline's
// processing thread and `mwdctl replay` both run frames through this, so a
// replay computes what the daemon computed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/frame_processor.hpp"
#include "core/tool_calibration.hpp"
#include "daemon/base/snapshot.hpp"
#include "daemon/display_protocol.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::daemon {

// Where the lines of a frame go. emit() hands the sink a formatter,
// format(buf, cap), that writes the line into a buffer of cap bytes and
// returns its length (0: it did not fit); the sink provides the buffer and
// calls it at most once, so nothing is allocated per line.
class LineSink {
 public:
  virtual ~LineSink() = default;
  template <typename Formatter>
  void emit(LineClass cls, std::int64_t mono_ns, const Formatter& format) noexcept {
    static_assert(std::is_nothrow_invocable_r_v<std::size_t, const Formatter&, char*, std::size_t>);
    line(
        cls, mono_ns,
        [](const void* f, char* buf, std::size_t cap) noexcept {
          return (*static_cast<const Formatter*>(f))(buf, cap);
        },
        &format);
  }

 protected:
  // What emit() calls: format(ctx, buf, cap) is the formatter behind ctx.
  using Format = std::size_t (*)(const void* ctx, char* buf, std::size_t cap) noexcept;
  virtual void line(LineClass cls, std::int64_t mono_ns, Format format, const void* ctx) noexcept = 0;
};

class FrameStage {
 public:
  FrameStage(const ToolCalibration& calibration, const ProcessorConfig& processor);  // throws on a bad config

  // Calibrates one frame at the temperature it carries (the calibration's
  // reference temperature when it carries none) and processes it. With live_lines, its SURVEY line and
  // (when the sweep moved) its SWEEP line go to sink; FIT and VECTOR lines
  // always do. No allocation, no exceptions.
  const ProcessedFrame& process(const drivers::RawFrame& raw, bool live_lines, LineSink& sink) noexcept;

  // The snapshot of the frame just processed; frames is the count so far.
  Snapshot snapshot(std::uint64_t frames) const noexcept;

  FrameProcessor& processor() noexcept { return processor_; }
  const FrameProcessor& processor() const noexcept { return processor_; }
  const ProcessedFrame& last() const noexcept { return last_; }
  const ToolCalibration& calibration() const noexcept { return calibration_; }
  // The station survey of the frame just processed (valid when it returned
  // station_survey), with the calibration's id. No allocation.
  StationSurvey station_survey() const noexcept;

 private:
  ToolCalibration calibration_;
  FrameProcessor processor_;
  ProcessedFrame last_{};
  int last_filled_ = -1;
};

}  // namespace mwd::daemon
