// Station survey detection: decides, frame by frame, when the tool has been
// still long enough for a station survey (pumps off, pipe not moving, not
// rotating), or completes a survey the operator asked for, and hands back
// the averaged frame the survey is computed from.
//
// Stillness is judged over a "still period" that starts at the first frame
// after the tool last moved. Every new frame is held against the running
// means of the period so far: its toolface, its |g| and each g axis must be
// within the configured limits of those means, or the period restarts at
// that frame. Checking against the mean rather than the first frame keeps
// the noise of a single reference frame out of the test; a steady creep is
// caught once it has carried the frame a limit away from the mean, that is
// after a total drift of about twice the limit.
//
// Fixed storage: running sums for the still period, and a ring of the last
// command_window_s of good frames (sized in the constructor from the window
// and the highest frame rate) for command surveys. No allocation, no
// exceptions and no clocks after construction; time is the frames' mono_ns.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/angles.hpp"
#include "core/config_problem.hpp"
#include "core/frame.hpp"
#include "core/station_survey.hpp"
#include "core/survey.hpp"

namespace mwd {

// Limits for "the tool is still". The defaults are for accelerometers in g
// with about 0.0005 g of noise per axis and fluxgates in nT with about 20 nT,
// polled at 1 to 1000 Hz: each limit is several noise sigmas above what a
// still tool shows in its noisiest frame over a still time at 1000 Hz, and
// well below what rotation, tripping or pumping does.
struct StillConfig {
  // Time the tool must stay still before a survey is taken. Ten seconds is
  // a usual MWD setting: long enough for the string to settle after the
  // pumps go off and to average the noise down (100 frames at 10 Hz:
  // 0.00005 g, 2 nT), short enough not to cost rig time on a connection.
  double still_time_s = 10.0;

  // Largest toolface deviation from the still period's circular mean. The
  // noisiest toolface is the gravity one just above the 5 deg switch to the
  // magnetic one: 0.0005 g over |Gxy| = 0.087 g is 0.33 deg, so 3 deg is nine
  // sigmas, while rotation at even 1 rpm moves toolface by 6 deg a second.
  double max_toolface_change_deg = 3.0;

  // Largest deviation of a frame's |g| from the still period's mean |g|
  // (half the allowed spread). |g| has about the per-axis noise, 0.0005 g,
  // so 0.003 g is six sigmas (the noisiest of 10,000 frames is about 4.3);
  // pump vibration and the pipe's axial acceleration when it is picked up
  // or slacked off (0.03 m/s^2 is already 0.003 g) exceed it.
  double gravity_tolerance_g = 0.003;

  // Largest deviation of any g axis from its mean over the still period:
  // ten sigmas of the per-axis noise. It is what notices the tool being
  // tripped (inclination changing along the hole) or turned by a fraction
  // of a degree at high inclination, where the toolface limit alone would
  // allow gx and gy to swing by up to sin(3 deg) = 0.05 g.
  double max_gravity_axis_change_g = 0.005;

  // A command survey averages the frames of this much time before it (the
  // tool may be rotating: the operator decides). Two seconds: 20 frames at
  // 10 Hz, enough to bring the noise down by four or more, and only a third
  // of a turn at 10 rpm; a long window would smear a rotating tool's axes.
  double command_window_s = 2.0;

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting
};

enum class StationEvent : std::uint8_t {
  none,
  survey_ready,   // the tool has just been still for still_time_s; last() holds its average
  command_ready,  // the survey asked for by request_survey(); last() holds its average
};
const char* to_string(StationEvent e) noexcept;

// The averaged frame a station survey is computed from.
struct AveragedFrame {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // mean of the frames' g, calibrated units
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  // mean of the frames' h, calibrated units
  std::uint32_t frames = 0;                     // frames averaged (0: no survey yet)
  std::int64_t first_mono_ns = 0;               // first frame averaged
  std::int64_t last_mono_ns = 0;                // last frame averaged
  std::int64_t first_utc_ns = 0;
  std::int64_t last_utc_ns = 0;
  double md_m = std::numeric_limits<double>::quiet_NaN();  // measured depth, NaN when not given
  SurveyTrigger trigger = SurveyTrigger::still;
};

class StationDetector {
 public:
  // The command ring holds command_window_s at max_rate_hz; frames arriving
  // faster are still taken, the command window is then its newest frames.
  static constexpr double kDefaultMaxRateHz = 1000.0;

  // Validates config; throws std::invalid_argument on a bad config or a
  // max_rate_hz outside (0, 10000].
  explicit StationDetector(const StillConfig& config, double max_rate_hz = kDefaultMaxRateHz);

  // Feed every frame with its survey (compute_survey of frame.g, frame.h);
  // g in g, as the limits are.
  // At most one event per frame; a command survey due on the frame a still
  // survey also falls due comes first, and the still survey follows on the
  // next frame. A frame whose survey is not ok ends the still period (the
  // detector cannot vouch for the tool during it, so it also re-arms) and is
  // not averaged; a pending command waits for the next good frame. A gap of
  // still_time_s or more since the last good frame, or mono_ns going back,
  // also ends the still period (the frame starts a new one): a still survey
  // needs frames across its still time. Going back also empties the command
  // window, whose frames are then on another time base.
  StationEvent update(const Frame& frame, const Survey& survey) noexcept;

  // The next frame completes a command survey averaged over the good frames
  // of the last command_window_s (at least the completing frame), still or
  // not. A finite md_m is the depth of that survey (as set_next_depth); NaN
  // keeps a depth already given by set_next_depth.
  void request_survey(double md_m = std::numeric_limits<double>::quiet_NaN()) noexcept;

  // Measured depth of the next survey of either kind; used once, then NaN
  // again. NaN (or any non-finite value) clears it.
  void set_next_depth(double md_m) noexcept;

  // The survey of the last survey_ready or command_ready event.
  const AveragedFrame& last() const noexcept { return last_; }

  const StillConfig& config() const noexcept { return config_; }
  bool command_pending() const noexcept { return command_pending_; }
  // Seconds the tool has been still at the last frame (0 when not still).
  double still_seconds() const noexcept;
  // True once the current still period has had its survey (until the tool moves).
  bool surveyed() const noexcept { return surveyed_; }
  std::size_t command_capacity() const noexcept { return ring_.size(); }

 private:
  struct RingEntry {
    Eigen::Vector3d g;
    Eigen::Vector3d h;
    std::int64_t mono_ns;
    std::int64_t utc_ns;
  };

  void restart_still_period() noexcept;
  bool fits_still_period(const Frame& frame, const Survey& survey) const noexcept;
  void add_to_still_period(const Frame& frame, const Survey& survey) noexcept;
  void push_command_frame(const Frame& frame) noexcept;
  void fill_still_survey() noexcept;
  void fill_command_survey() noexcept;
  double take_next_depth() noexcept;

  StillConfig config_;
  std::int64_t still_time_ns_ = 0;
  std::int64_t command_window_ns_ = 0;

  // Still period: running sums since its first frame.
  std::size_t still_frames_ = 0;
  ToolfaceKind still_toolface_kind_ = ToolfaceKind::gravity;
  CircularMean still_toolface_;
  Eigen::Vector3d still_sum_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d still_sum_h_ = Eigen::Vector3d::Zero();
  double still_sum_total_gravity_ = 0.0;
  std::int64_t still_first_mono_ns_ = 0;
  std::int64_t still_first_utc_ns_ = 0;
  std::int64_t still_last_mono_ns_ = 0;
  std::int64_t still_last_utc_ns_ = 0;
  bool surveyed_ = false;

  // Last good frame's time, to notice gaps and time going back.
  bool have_previous_ = false;
  std::int64_t previous_mono_ns_ = 0;

  // Command ring: the newest good frames, oldest overwritten. Sized once.
  std::vector<RingEntry> ring_;
  std::size_t ring_next_ = 0;   // where the next frame goes
  std::size_t ring_count_ = 0;  // frames held

  bool command_pending_ = false;
  double next_md_m_ = std::numeric_limits<double>::quiet_NaN();
  AveragedFrame last_;
};

}  // namespace mwd
