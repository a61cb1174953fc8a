#include "core/vector_model.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/angles.hpp"
#include "core/survey.hpp"

namespace mwd {

const char* to_string(VectorFitStatus s) noexcept {
  switch (s) {
    case VectorFitStatus::ok: return "ok";
    case VectorFitStatus::no_sweeps: return "no sweep given, or a sweep without frames";
    case VectorFitStatus::non_finite_input: return "a reading or the reference field is NaN, infinite or out of range";
    case VectorFitStatus::gravity_zero: return "an accelerometer vector is zero";
    case VectorFitStatus::too_few_frames: return "fewer residuals than unknowns";
    case VectorFitStatus::did_not_converge: return "least squares did not converge";
  }
  return "unknown";
}

namespace {

// One frame prepared for the solve: its sweep, the NED-to-tool rotation
// without the azimuth part, (Ry(I) Rz(phi))^T, and the measured field.
struct PreparedFrame {
  Eigen::Index station = 0;
  Eigen::Matrix3d level_to_tool;
  Eigen::Vector3d h;
};

// Rz(A)^T * B_ned: the Earth field in the frame turned to the tool's azimuth.
Eigen::Vector3d field_at_azimuth(double horizontal, double vertical, double azimuth_rad) {
  return {horizontal * std::cos(azimuth_rad), -horizontal * std::sin(azimuth_rad), vertical};
}

// Residuals h - (R^T B_ned + b), and (optionally) their Jacobian.
// Parameters: x = [bx, by, bz, A_1 .. A_S] (azimuths in radians).
void evaluate(const std::vector<PreparedFrame>& frames, const Eigen::VectorXd& x, double horizontal, double vertical,
              Eigen::VectorXd& residual, Eigen::MatrixXd* jacobian) {
  const Eigen::Vector3d bias = x.head<3>();
  if (jacobian) jacobian->setZero();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const PreparedFrame& f = frames[i];
    const Eigen::Index row = static_cast<Eigen::Index>(3 * i);
    const double a = x(3 + f.station);
    residual.segment<3>(row) = f.h - f.level_to_tool * field_at_azimuth(horizontal, vertical, a) - bias;
    if (jacobian) {
      const Eigen::Vector3d dq(-horizontal * std::sin(a), -horizontal * std::cos(a), 0.0);
      jacobian->block<3, 3>(row, 0) = -Eigen::Matrix3d::Identity();
      jacobian->block<3, 1>(row, 3 + f.station) = -f.level_to_tool * dq;
    }
  }
}

// Residual variance times (J^T J)^-1 at x, diagonal only, from the SVD of the
// R factor of J = QR (the singular values of J without forming J^T J).
// Parameters in a null direction get an infinite variance.
Eigen::VectorXd linearised_variance(const std::vector<PreparedFrame>& frames, const Eigen::VectorXd& x,
                                    double horizontal, double vertical, double variance, double rank_tolerance,
                                    Eigen::MatrixXd& jacobian, int& rank) {
  const Eigen::Index unknowns = x.size();
  Eigen::VectorXd residual(jacobian.rows());
  evaluate(frames, x, horizontal, vertical, residual, &jacobian);
  const Eigen::MatrixXd r_factor = jacobian.householderQr().matrixQR().topRows(unknowns).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(r_factor, Eigen::ComputeFullV);
  const Eigen::VectorXd& singular = svd.singularValues();
  const double threshold = rank_tolerance * singular(0);
  Eigen::VectorXd result = Eigen::VectorXd::Zero(unknowns);
  rank = 0;
  for (Eigen::Index k = 0; k < unknowns; ++k) {
    const Eigen::VectorXd v2 = svd.matrixV().col(k).cwiseAbs2();
    if (singular(k) > threshold) {
      ++rank;
      result += v2 * (variance / (singular(k) * singular(k)));
    } else {
      for (Eigen::Index i = 0; i < unknowns; ++i)
        if (v2(i) > 1e-12) result(i) = std::numeric_limits<double>::infinity();
    }
  }
  return result;
}

std::string format_number(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

VectorFit fit_vector_model(std::span<const VectorSweep> sweeps, const EarthField& reference,
                           const VectorModelLimits& limits) {
  VectorFit fit;
  if (sweeps.empty()) return fit;
  if (!std::isfinite(reference.total) || !(reference.total > 0.0) || !std::isfinite(reference.dip_deg) ||
      std::abs(reference.dip_deg) >= 90.0) {
    fit.status = VectorFitStatus::non_finite_input;
    return fit;
  }
  const double dip = deg_to_rad(reference.dip_deg);
  const double horizontal = reference.total * std::cos(dip);
  const double vertical = reference.total * std::sin(dip);

  // Attitude of every frame from its accelerometers; the starting azimuth of
  // each sweep is the circular mean of its raw azimuths.
  const Eigen::Index station_count = static_cast<Eigen::Index>(sweeps.size());
  std::vector<PreparedFrame> frames;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3 + station_count);
  fit.stations.resize(sweeps.size());
  for (Eigen::Index s = 0; s < station_count; ++s) {
    const VectorSweep& sweep = sweeps[static_cast<std::size_t>(s)];
    if (sweep.frames.empty()) {
      fit.status = VectorFitStatus::no_sweeps;
      return fit;
    }
    CircularMean raw_azimuth;
    double inclination_sum = 0.0;
    for (const VectorFrame& vf : sweep.frames) {
      if (!vf.g.allFinite() || !vf.h.allFinite()) {
        fit.status = VectorFitStatus::non_finite_input;
        return fit;
      }
      const Survey sv = compute_survey(vf.g, vf.h);
      if (sv.status == SurveyStatus::gravity_zero) {
        fit.status = VectorFitStatus::gravity_zero;
        return fit;
      }
      // A zero field only spoils the starting azimuth, not the attitude.
      if (sv.ok()) raw_azimuth.add(sv.azimuth_deg);
      const Eigen::Matrix3d level_from_tool =
          (Eigen::AngleAxisd(deg_to_rad(sv.inclination_deg), Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(deg_to_rad(sv.gravity_toolface_deg), Eigen::Vector3d::UnitZ()))
              .toRotationMatrix();
      frames.push_back({s, level_from_tool.transpose(), vf.h});
      inclination_sum += sv.inclination_deg;
    }
    VectorStationResult& st = fit.stations[static_cast<std::size_t>(s)];
    st.frames = sweep.frames.size();
    st.inclination_deg = inclination_sum / static_cast<double>(sweep.frames.size());
    x(3 + s) = deg_to_rad(raw_azimuth.mean_deg());
  }
  const Eigen::Index unknowns = 3 + station_count;
  const Eigen::Index rows = static_cast<Eigen::Index>(3 * frames.size());
  if (rows <= unknowns) {
    fit.status = VectorFitStatus::too_few_frames;
    return fit;
  }

  Eigen::VectorXd residual(rows);
  Eigen::MatrixXd jacobian(rows, unknowns);
  // With the azimuths fixed the model is linear in b: start from the mean residual.
  evaluate(frames, x, horizontal, vertical, residual, nullptr);
  x.head<3>() = residual.reshaped(3, rows / 3).rowwise().mean();

  // Levenberg-Marquardt with Marquardt's diagonal scaling. Each step solves the
  // damped problem [J; sqrt(lambda) D] dx = [-r; 0] by QR, never J^T J itself,
  // so an unobservable direction (the no-go zone) only slows the step down.
  evaluate(frames, x, horizontal, vertical, residual, &jacobian);
  double cost = residual.squaredNorm();
  double lambda = 1e-6;
  bool converged = false;
  Eigen::MatrixXd augmented(rows + unknowns, unknowns);
  Eigen::VectorXd rhs(rows + unknowns);
  Eigen::VectorXd trial_residual(rows);
  for (fit.iterations = 0; fit.iterations < limits.max_iterations && !converged; ++fit.iterations) {
    const Eigen::VectorXd scale = jacobian.colwise().norm().transpose().cwiseMax(std::numeric_limits<double>::min());
    bool accepted = false;
    while (!accepted && lambda < 1e12) {
      augmented.topRows(rows) = jacobian;
      augmented.bottomRows(unknowns) = (std::sqrt(lambda) * scale).asDiagonal();
      rhs.head(rows) = -residual;
      rhs.tail(unknowns).setZero();
      const Eigen::VectorXd step = augmented.householderQr().solve(rhs);
      const Eigen::VectorXd trial = x + step;
      evaluate(frames, trial, horizontal, vertical, trial_residual, nullptr);
      const double trial_cost = trial_residual.squaredNorm();
      if (std::isfinite(trial_cost) && trial_cost <= cost) {
        accepted = true;
        // Step small against the field (bias) and against a radian (azimuths).
        const double relative_step = std::max(step.head<3>().cwiseAbs().maxCoeff() / reference.total,
                                              step.tail(station_count).cwiseAbs().maxCoeff());
        x = trial;
        const double previous_cost = cost;
        cost = trial_cost;
        lambda = std::max(lambda * 0.1, 1e-12);
        converged = relative_step < limits.step_tolerance || previous_cost - cost <= 1e-12 * previous_cost;
        evaluate(frames, x, horizontal, vertical, residual, &jacobian);
      } else {
        lambda *= 10.0;
      }
    }
    // No step lowers the cost any further: x is the minimum to working precision.
    if (!accepted) converged = true;
  }
  if (!converged) {
    fit.status = VectorFitStatus::did_not_converge;
    return fit;
  }

  // Sigmas: residual variance times (J^T J)^-1. Near a singular geometry (the
  // no-go zone) the linearised covariance depends on how close the estimate
  // happened to fall to the singular point: the sigma shrinks fast as the
  // estimate moves away from it. So it is also evaluated along each azimuth's
  // own confidence interval (kProbeSteps points either way, out to
  // kAzimuthProbeSigmas of its sigma), and the largest variance met is the one
  // reported. There the distance from the singular point grows only as the
  // square root of the noise, so the interval almost always reaches back over
  // it; elsewhere the sigmas change by a few percent at most.
  const double variance = cost / static_cast<double>(rows - unknowns);
  Eigen::VectorXd parameter_variance =
      linearised_variance(frames, x, horizontal, vertical, variance, limits.rank_tolerance, jacobian, fit.rank);
  constexpr double kAzimuthProbeSigmas = 6.0;
  constexpr double kMaxProbeRad = deg_to_rad(5.0);
  const Eigen::VectorXd at_solution = parameter_variance;
  constexpr int kProbeSteps = 12;
  for (Eigen::Index s = 0; s < station_count; ++s) {
    if (!std::isfinite(at_solution(3 + s))) continue;
    const double reach = std::min(kAzimuthProbeSigmas * std::sqrt(at_solution(3 + s)), kMaxProbeRad);
    for (int step = -kProbeSteps; step <= kProbeSteps; ++step) {
      if (step == 0) continue;
      Eigen::VectorXd shifted = x;
      shifted(3 + s) += reach * step / kProbeSteps;
      int probe_rank = 0;
      parameter_variance = parameter_variance.cwiseMax(linearised_variance(
          frames, shifted, horizontal, vertical, variance, limits.rank_tolerance, jacobian, probe_rank));
    }
  }

  fit.status = VectorFitStatus::ok;
  fit.bias = x.head<3>();
  fit.bias_sigma = parameter_variance.head<3>().cwiseSqrt();
  fit.residual_rms = std::sqrt(cost / static_cast<double>(rows));
  for (Eigen::Index s = 0; s < station_count; ++s) {
    VectorStationResult& st = fit.stations[static_cast<std::size_t>(s)];
    st.azimuth_deg = wrap_360(rad_to_deg(x(3 + s)));
    st.azimuth_sigma_deg = rad_to_deg(std::sqrt(parameter_variance(3 + s)));
  }

  // Observability: say which sigma is over its limit and, where the geometry
  // explains it, why.
  std::vector<std::string> reasons;
  if (fit.rank < unknowns)
    reasons.push_back("the Jacobian has rank " + std::to_string(fit.rank) + " of " + std::to_string(unknowns));
  bool all_horizontal_east_west = true;
  for (const VectorStationResult& st : fit.stations)
    all_horizontal_east_west = all_horizontal_east_west && std::abs(st.inclination_deg - 90.0) < 30.0 &&
                               std::abs(std::sin(deg_to_rad(st.azimuth_deg))) > 0.85;
  static constexpr const char* kAxisNames[] = {"bx", "by", "bz (axial)"};
  for (int axis = 0; axis < 3; ++axis) {
    if (!(fit.bias_sigma(axis) <= limits.max_bias_sigma_nt)) {
      std::string why = std::string("bias ") + kAxisNames[axis] + " sigma " +
                        format_number("%.4g", fit.bias_sigma(axis)) + " exceeds the limit " +
                        format_number("%.4g", limits.max_bias_sigma_nt);
      if (axis == 2 && all_horizontal_east_west)
        why +=
            ": the axial bias is unobservable near horizontal east-west (the short-collar "
            "no-go zone); add a sweep at another inclination or azimuth";
      reasons.push_back(why);
    }
  }
  for (std::size_t s = 0; s < fit.stations.size(); ++s) {
    const VectorStationResult& st = fit.stations[s];
    if (!(st.azimuth_sigma_deg <= limits.max_azimuth_sigma_deg)) {
      std::string why = "station " + std::to_string(s + 1) + " azimuth sigma " +
                        format_number("%.4g", st.azimuth_sigma_deg) + " deg exceeds the limit " +
                        format_number("%.4g", limits.max_azimuth_sigma_deg) + " deg";
      if (st.inclination_deg < 10.0 || st.inclination_deg > 170.0)
        why += ": near vertical the azimuth is weakly determined";
      reasons.push_back(why);
    }
  }
  fit.weak = !reasons.empty();
  for (std::size_t i = 0; i < reasons.size(); ++i) fit.reason += (i ? "; " : "") + reasons[i];
  return fit;
}

double vector_corrected_azimuth_deg(const Eigen::Vector3d& g, const Eigen::Vector3d& h,
                                    const Eigen::Vector3d& bias) noexcept {
  return compute_survey(g, h - bias).azimuth_deg;
}

}  // namespace mwd
