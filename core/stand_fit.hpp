// Estimating a tool's sensor calibration (core/tool_calibration.hpp) from a
// calibration-stand run: positions whose attitude the stand knows, each with
// the tool's temperature and its averaged raw counts.
//
// At a known attitude the true vectors are known in the tool frame: gravity
// (the stand's local gravity, straight down) and the reference field (total
// and dip, at the position's magnetic azimuth), as core/sensor_model.hpp
// gives them. Per triad, the fit finds K_k and b_k (k = 0 .. order) that
// minimise the sum over positions of |K(T)·(raw − b(T)) − v|², by Gauss-Newton
// from a linear start, and reports each parameter's one-sigma from the fit's
// covariance (the residual variance times (JᵀJ)⁻¹), the rank and the
// condition of the problem, as `mwdctl fit` does for the paper's model.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/sensor_model.hpp"
#include "core/tool_calibration.hpp"

namespace mwd {

struct StandPosition {
  Attitude attitude;  // the stand's: inclination, magnetic azimuth, gravity toolface
  double temp_c = 25.0;
  Eigen::Vector3d g_raw = Eigen::Vector3d::Zero();  // counts
  Eigen::Vector3d h_raw = Eigen::Vector3d::Zero();  // counts
};

struct StandReference {
  double gravity_g = 1.0;  // the stand's local gravity, in g
  EarthField field;        // total in nT, dip in degrees
};

// One triad's estimate.
struct TriadEstimate {
  TriadCalibration triad;
  // One-sigma of each coefficient, laid out as triad's.
  std::array<Eigen::Vector3d, kMaxCalibrationOrder + 1> bias_sigma{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  std::array<Eigen::Matrix3d, kMaxCalibrationOrder + 1> matrix_sigma{
      {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()}};
  double residual_rms = 0.0;  // per component of K(T)·(raw − b(T)) − v, in g or nT
  int parameters = 0;
  int rank = 0;            // of the scaled Jacobian
  double condition = 0.0;  // of the scaled Jacobian
  int iterations = 0;
};

// Per position, what the calibration leaves: |g| − gravity, |h| − total, dip − reference dip.
struct PositionResidual {
  double gravity_g = 0.0;
  double field_nt = 0.0;
  double dip_deg = 0.0;
};

struct StandFit {
  bool ok = false;
  std::string reason;  // when !ok: why the positions do not determine the model
  TriadEstimate accelerometer;
  TriadEstimate magnetometer;
  std::vector<PositionResidual> residuals;  // one per position, in order
};

struct StandFitLimits {
  // The scaled Jacobian's condition above which the model is not determined.
  double max_condition = 1e8;
};

// Fits both triads with polynomials of `order` about t0. Refuses (ok false,
// with the reason) an order outside 0 .. kMaxCalibrationOrder, fewer
// equations than unknowns, a rank-deficient or ill-conditioned problem, or a
// fit that does not converge.
StandFit fit_stand(const std::vector<StandPosition>& positions, const StandReference& reference, double t0, int order,
                   const StandFitLimits& limits = {});

}  // namespace mwd
