// Vector interference model: a hard-iron bias b fixed in the tool frame,
// estimated by nonlinear least squares from one or several rotation sweeps
// against a reference field (total, dip). Unlike the seed's polynomial it
// sees the constant part of the error, and a bias found at one station
// carries to every other station. The unknowns are b and each station's
// magnetic azimuth A_s; inclination and toolface of every frame come from the
// accelerometers. Each frame contributes the three residuals
//   h - (R(I, A_s, phi)^T * B_ned + b),   B_ned = (B cos dip, 0, B sin dip),
// with R the tool-to-NED rotation of core/sensor_model. Units are those of the
// magnetometer (nT for a calibrated tool, counts for raw data).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/sensor_model.hpp"

namespace mwd {

struct VectorFrame {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
};

// The frames of one rotation sweep at one station (one azimuth unknown).
struct VectorSweep {
  std::vector<VectorFrame> frames;
};

struct VectorModelLimits {
  // Above these one-sigma values the solution is weak and not to be used.
  // The bias limit is in the magnetometer's units (nT for a calibrated tool).
  double max_bias_sigma_nt = 200.0;
  double max_azimuth_sigma_deg = 0.5;
  int max_iterations = 200;
  // Converged when the largest step is below this, in field units / radians.
  double step_tolerance = 1e-9;
  // Singular values of the Jacobian below this fraction of the largest count as zero.
  double rank_tolerance = 1e-12;
};

enum class VectorFitStatus : std::uint8_t {
  ok,
  no_sweeps,         // no sweep given, or a sweep without frames
  non_finite_input,  // a NaN or infinite reading, or a bad reference field
  gravity_zero,      // an accelerometer vector is zero: no attitude
  too_few_frames,    // fewer residuals than unknowns
  did_not_converge,  // Levenberg-Marquardt ran out of iterations
};
const char* to_string(VectorFitStatus s) noexcept;

struct VectorStationResult {
  double inclination_deg = 0.0;  // circular mean over the sweep's frames
  double azimuth_deg = 0.0;      // estimated magnetic azimuth, [0, 360)
  double azimuth_sigma_deg = 0.0;
  std::size_t frames = 0;
};

struct VectorFit {
  VectorFitStatus status = VectorFitStatus::no_sweeps;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  // One-sigma, from the residual variance times (J^T J)^-1, the largest over the
  // solution and points along each azimuth's interval of 6 sigma either way (see vector_model.cpp);
  // infinite where unobservable.
  Eigen::Vector3d bias_sigma = Eigen::Vector3d::Zero();
  std::vector<VectorStationResult> stations;
  double residual_rms = 0.0;  // per axis, field units
  int iterations = 0;
  int rank = 0;        // numerical rank of the Jacobian at the solution
  bool weak = false;   // a sigma exceeds its limit (or the rank is short)
  std::string reason;  // why weak (empty when not)

  bool ok() const noexcept { return status == VectorFitStatus::ok; }
  bool usable() const noexcept { return ok() && !weak; }
};

// Solves all sweeps jointly. Never throws; bad input comes back as a status.
VectorFit fit_vector_model(std::span<const VectorSweep> sweeps, const EarthField& reference,
                           const VectorModelLimits& limits = {});

// The ordinary azimuth formula applied to the corrected field h - bias.
double vector_corrected_azimuth_deg(const Eigen::Vector3d& g, const Eigen::Vector3d& h,
                                    const Eigen::Vector3d& bias) noexcept;

}  // namespace mwd
