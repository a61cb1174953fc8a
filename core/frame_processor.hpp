// The per-frame computation of mwdd, free of I/O and clocks: survey, live
// compensation, sweep collection and the refit when a sweep completes.
// The daemon's processing thread owns one FrameProcessor and calls process()
// for every frame; tests and benchmarks drive it the same way.
#pragma once

#include <cstdint>
#include <optional>

#include "core/compensator.hpp"
#include "core/config_problem.hpp"
#include "core/correction_rule.hpp"
#include "core/fit_status.hpp"
#include "core/frame.hpp"
#include "core/reference_azimuth.hpp"
#include "core/sensor_model.hpp"
#include "core/station_detector.hpp"
#include "core/station_survey.hpp"
#include "core/survey.hpp"
#include "core/survey_qc.hpp"
#include "core/sweep_collector.hpp"
#include "core/sweep_fit.hpp"
#include "core/sweep_frames.hpp"
#include "core/trig_polynomial.hpp"
#include "core/vector_tracker.hpp"

namespace mwd {

// Declination and grid convergence, from configuration (degrees, east positive).
struct NorthReference {
  double declination_deg = 0.0;       // true = magnetic + declination
  double grid_convergence_deg = 0.0;  // grid = true - convergence
  double to_true(double magnetic_deg) const noexcept;
  double to_grid(double magnetic_deg) const noexcept;
};

struct ProcessorConfig {
  SurveyLimits survey;
  SweepConfig sweep;  // sweep.order is the fit order
  TrigFitLimits fit_limits;
  double max_fit_residual_rms_deg = 1.0;  // a refit leaving more than this is refused
  StationTolerance station;
  ReferenceMode reference_mode = ReferenceMode::fixed;
  std::optional<double> reference_azimuth_deg;  // known azimuth for the first station
  NorthReference north;
  // The reference field at the rig (total in the magnetometer's units, dip):
  // it enables the field and dip QC and, with vector_enabled, the vector model.
  std::optional<EarthField> reference_field;
  bool vector_enabled = true;
  VectorTrackerConfig vector;
  QcLimits qc;
  // Station surveys: taken when the tool has been still (see core/station_detector.hpp)
  // or on request. max_frame_rate_hz sizes the look-back of a requested survey.
  bool station_surveys = true;
  StillConfig still;
  double max_frame_rate_hz = StationDetector::kDefaultMaxRateHz;

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting
};

enum class FitEvent : std::uint8_t {
  none,
  installed,                // a new fit is active
  refused_fit,              // rank, condition or too few angles: see last_sweep_fit()
  refused_residual,         // residual rms above the configured bound
  refused_given_reference,  // sweep-mean fit would replace a given-reference fit
};
const char* to_string(FitEvent e) noexcept;

struct ProcessedFrame {
  Frame frame;
  Survey survey;
  Correction correction;
  double azimuth_raw_true_deg = 0.0;
  double azimuth_raw_grid_deg = 0.0;
  double azimuth_true_deg = 0.0;  // compensated
  double azimuth_grid_deg = 0.0;  // compensated
  SweepEvent sweep_event = SweepEvent::added;
  int sectors_filled = 0;
  int sectors = 0;
  FitEvent fit_event = FitEvent::none;
  // The vector model: the survey of h - b when a solution is in force.
  bool has_vector = false;
  Survey vector_survey;
  double azimuth_vector_true_deg = 0.0;
  double azimuth_vector_grid_deg = 0.0;
  VectorEvent vector_event = VectorEvent::none;   // a sweep was solved on this frame
  CorrectionModel model = CorrectionModel::none;  // what correction.azimuth_deg is
  SurveyQc qc;
  FitStatus fit_status = FitStatus::no_fit;  // after this frame (a refit on it included)
  bool station_survey = false;               // this frame completed a station survey: see last_station_survey()
};

class FrameProcessor {
 public:
  explicit FrameProcessor(const ProcessorConfig& config);  // validates; throws

  // No allocation, no exceptions.
  ProcessedFrame process(const Frame& frame) noexcept;

  // A known azimuth for the next sweep at the current station (calibrate command).
  void give_reference(double azimuth_deg) noexcept;
  // A station survey on the next frame, averaged over the last few frames;
  // md_m is its measured depth (NaN: none given). Ignored when station surveys are off.
  void request_survey(double md_m) noexcept;
  // The last station survey (valid after process() returned station_survey).
  // Its id is 0: the survey log numbers it.
  const StationSurvey& last_station_survey() const noexcept { return station_; }
  bool survey_pending() const noexcept { return detector_ && detector_->command_pending(); }
  // How long the tool has been still (rotation stopped, G steady), in seconds.
  double still_seconds() const noexcept { return detector_ ? detector_->still_seconds() : 0.0; }
  std::uint64_t station_surveys() const noexcept { return station_surveys_; }
  // Restores a fit saved before a restart; it is treated as any installed fit.
  // A fit made on top of a vector solution needs that solution restored first.
  InstallResult restore(const ActiveFit& fit) noexcept;
  void restore_vector(const VectorSolution& solution) noexcept;

  const ProcessorConfig& config() const noexcept { return config_; }
  const Compensator& compensator() const noexcept { return compensator_; }
  const SweepCollector& collector() const noexcept { return collector_; }
  const ReferenceAzimuth& reference() const noexcept { return reference_; }
  // The sweep and fit of the last completed sweep, accepted or not. In vector
  // mode the sweep is the one the polynomial was fitted to: its sector
  // azimuths are those of h - b.
  const Sweep& last_sweep() const noexcept { return fitted_sweep_; }
  const SweepFit& last_sweep_fit() const noexcept { return last_fit_; }
  // The vector model, when a reference field is configured (else nullptr).
  const VectorTracker* vector() const noexcept { return tracker_ ? &*tracker_ : nullptr; }
  // The fit's status now (core/fit_status.hpp).
  FitStatus fit_status() const noexcept { return compensator_.status(); }
  std::uint64_t fits_installed() const noexcept { return fits_installed_; }
  std::uint64_t fits_refused() const noexcept { return fits_refused_; }

 private:
  FitEvent refit(const Frame& frame, VectorEvent vector_event) noexcept;
  FitEvent install_fit(const Frame& frame, const Sweep& sweep, std::uint64_t basis_id) noexcept;
  void take_station_survey(const AveragedFrame& a, const CalibrationQc& calibration) noexcept;
  VectorEvent solve_vector(const Frame& frame) noexcept;
  CorrectionInputs correction_inputs(bool vector_in_force, CorrectionSite site) const noexcept;

  ProcessorConfig config_;
  Compensator compensator_;
  SweepCollector collector_;
  ReferenceAzimuth reference_;
  std::optional<VectorTracker> tracker_;
  std::optional<SweepFrameStore> frames_;  // the open sweep's frames, for the vector model
  std::optional<StationDetector> detector_;
  StationSurvey station_{};
  std::uint64_t station_surveys_ = 0;
  SweepFit last_fit_{};
  Sweep fitted_sweep_{};
  double last_inclination_deg_;
  std::uint64_t fits_installed_ = 0;
  std::uint64_t fits_refused_ = 0;
  std::uint64_t next_fit_id_ = 1;
};

}  // namespace mwd
