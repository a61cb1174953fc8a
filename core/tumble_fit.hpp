// A tool's sensor calibration from a tumble: readings at attitudes nobody
// measured, each with the tool's temperature and its averaged raw counts.
//
// Without known attitudes only what does not depend on the attitude can be
// held: |g| = the local gravity, |h| = the total field, and the angle between
// them (the dip: ĝ·ĥ = sin dip, g pointing down). That fixes the biases, the
// scales and the non-orthogonality of each triad, and the magnetometer's
// alignment to the accelerometer, but not where the sensor block points in
// the tool: any common rotation of both triads keeps every constraint. The
// convention that fixes it: the accelerometer's K0 is symmetric, so the tool
// frame is the accelerometer's own axes turned as little as possible to make
// them orthogonal. A tilt of the block in the housing, the toolface zero and
// a misalignment that drifts with temperature are therefore not calibrated
// (docs/calibration.md says what that costs). The temperature terms are the
// biases and the per-axis scales only:
//
//   K(T) = K0 · diag(1 + Σ_{k≥1} s_k (T − T0)^k),   b(T) = Σ b_k (T − T0)^k.
//
// The fit is Levenberg-Marquardt on the three constraints of every reading
// (gravity in g, field as a fraction of the total, dip in radians: errors of
// a comparable size), from a start at the readings' mean and a common scale.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/stand_fit.hpp"
#include "core/tool_calibration.hpp"

namespace mwd {

struct TumbleReading {
  double temp_c = 25.0;
  Eigen::Vector3d g_raw = Eigen::Vector3d::Zero();  // counts
  Eigen::Vector3d h_raw = Eigen::Vector3d::Zero();  // counts
};

struct TumbleFitLimits {
  double max_condition = 1e8;
  int max_iterations = 200;
};

// Fits both triads with temperature terms of `order` (biases and scales)
// about t0. Refuses (ok false, with the reason) an order outside
// 0 .. kMaxCalibrationOrder, fewer constraints than unknowns, a
// rank-deficient or ill-conditioned problem, or a fit that does not converge.
// The result is a stand fit's (core/stand_fit.hpp): both triads' estimates,
// whose rank and condition are those of the joint problem, and the residuals
// per reading.
StandFit fit_tumble(const std::vector<TumbleReading>& readings, const StandReference& reference, double t0, int order,
                    const TumbleFitLimits& limits = {});

}  // namespace mwd
