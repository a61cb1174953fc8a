#include "core/stand_fit.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/angles.hpp"

namespace mwd {

namespace {

// The parameters of one triad, per order k: K_k row by row (9), then b_k (3).
constexpr int kPerOrder = 12;

int parameter_count(int order) { return kPerOrder * (order + 1); }

TriadCalibration unpack(const Eigen::VectorXd& x, int order) {
  TriadCalibration t;
  t.order = order;
  for (int k = 0; k <= order; ++k) {
    const auto i = static_cast<std::size_t>(k);
    for (int e = 0; e < 9; ++e) t.matrix[i](e / 3, e % 3) = x(kPerOrder * k + e);
    for (int a = 0; a < 3; ++a) t.bias[i](a) = x(kPerOrder * k + 9 + a);
  }
  return t;
}

double power(double dt, int k) { return std::pow(dt, k); }

// The residuals K(T)·(raw − b(T)) − v and their Jacobian at x.
void residuals_and_jacobian(const Eigen::VectorXd& x, int order, const std::vector<Eigen::Vector3d>& raw,
                            const std::vector<Eigen::Vector3d>& truth, const std::vector<double>& dts,
                            Eigen::VectorXd& r, Eigen::MatrixXd& j) {
  const TriadCalibration t = unpack(x, order);
  const auto n = static_cast<Eigen::Index>(raw.size());
  r.resize(3 * n);
  j.setZero(3 * n, parameter_count(order));
  for (Eigen::Index p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const double dt = dts[i];
    const Eigen::Matrix3d k_t = t.matrix_at(dt);
    const Eigen::Vector3d u = raw[i] - t.bias_at(dt);
    r.segment<3>(3 * p) = k_t * u - truth[i];
    for (int k = 0; k <= order; ++k) {
      const double w = power(dt, k);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) j(3 * p + a, kPerOrder * k + 3 * a + c) = w * u(c);
      j.block<3, 3>(3 * p, kPerOrder * k + 9) = -w * k_t;
    }
  }
}

// The linear start: v = K(T)·raw − d(T), linear in K_k and d_k; then
// b(T) = K(T)⁻¹·d(T) to first order in dt.
bool linear_start(int order, const std::vector<Eigen::Vector3d>& raw, const std::vector<Eigen::Vector3d>& truth,
                  const std::vector<double>& dts, Eigen::VectorXd& x) {
  const auto n = static_cast<Eigen::Index>(raw.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * n, parameter_count(order));
  Eigen::VectorXd rhs(3 * n);
  for (Eigen::Index p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    for (int k = 0; k <= order; ++k) {
      const double w = power(dts[i], k);
      for (int row = 0; row < 3; ++row) {
        for (int c = 0; c < 3; ++c) a(3 * p + row, kPerOrder * k + 3 * row + c) = w * raw[i](c);
        a(3 * p + row, kPerOrder * k + 9 + row) = -w;
      }
    }
    rhs.segment<3>(3 * p) = truth[i];
  }
  const Eigen::VectorXd scale = a.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd scaled = a * scale.cwiseInverse().asDiagonal();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  if (qr.rank() < scaled.cols()) return false;
  const Eigen::VectorXd y = qr.solve(rhs).cwiseQuotient(scale);
  // y holds K_k and d_k; turn d into b.
  x = y;
  Eigen::Matrix3d k0;
  for (int e = 0; e < 9; ++e) k0(e / 3, e % 3) = y(e);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(k0);
  if (!lu.isInvertible()) return false;
  const Eigen::Vector3d b0 = lu.solve(Eigen::Vector3d(y.segment<3>(9)));
  x.segment<3>(9) = b0;
  for (int k = 1; k <= order; ++k) {
    Eigen::Matrix3d kk;
    for (int e = 0; e < 9; ++e) kk(e / 3, e % 3) = y(kPerOrder * k + e);
    // d_k = K_0 b_k + K_k b_0 + ... to first order: b_k = K_0⁻¹ (d_k − K_k b_0).
    x.segment<3>(kPerOrder * k + 9) = lu.solve(Eigen::Vector3d(y.segment<3>(kPerOrder * k + 9) - kk * b0));
  }
  return true;
}

bool fit_triad(int order, const std::vector<Eigen::Vector3d>& raw, const std::vector<Eigen::Vector3d>& truth,
               const std::vector<double>& dts, const StandFitLimits& limits, const char* name, TriadEstimate& out,
               std::string& reason) {
  const int np = parameter_count(order);
  const auto m = static_cast<Eigen::Index>(3 * raw.size());
  out.parameters = np;
  char buf[200];
  if (m <= np) {
    std::snprintf(buf, sizeof buf, "%s: %lld equations do not determine %d parameters (order %d)", name,
                  static_cast<long long>(m), np, order);
    reason = buf;
    return false;
  }
  Eigen::VectorXd x;
  if (!linear_start(order, raw, truth, dts, x)) {
    std::snprintf(buf, sizeof buf,
                  "%s: the positions do not determine the model (rank deficient: spread them over the sphere%s)", name,
                  order > 0 ? " and the temperatures" : "");
    reason = buf;
    return false;
  }
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  double cost = 0.0;
  bool converged = false;
  for (int it = 0; it < 30; ++it) {
    residuals_and_jacobian(x, order, raw, truth, dts, r, j);
    cost = r.squaredNorm();
    const Eigen::VectorXd scale = j.colwise().norm().transpose().cwiseMax(1e-300);
    const Eigen::MatrixXd scaled = j * scale.cwiseInverse().asDiagonal();
    const Eigen::VectorXd step = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(scaled).solve(-r);
    x += step.cwiseQuotient(scale);
    out.iterations = it + 1;
    if (step.norm() < 1e-12 * (1.0 + (x.cwiseProduct(scale)).norm())) {
      converged = true;
      break;
    }
  }
  residuals_and_jacobian(x, order, raw, truth, dts, r, j);
  cost = r.squaredNorm();
  if (!converged || !std::isfinite(cost)) {
    std::snprintf(buf, sizeof buf, "%s: the fit did not converge in %d iterations", name, out.iterations);
    reason = buf;
    return false;
  }
  // Rank, condition and covariance from the scaled Jacobian's SVD.
  const Eigen::VectorXd scale = j.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd scaled = j * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const double tol = s(0) * 1e-12 * static_cast<double>(std::max<Eigen::Index>(m, np));
  out.rank = static_cast<int>((s.array() > tol).count());
  out.condition = s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
  if (out.rank < np || !(out.condition <= limits.max_condition)) {
    std::snprintf(buf, sizeof buf,
                  "%s: the positions do not determine the model (rank %d of %d, condition %.3g, limit %.3g)", name,
                  out.rank, np, out.condition, limits.max_condition);
    reason = buf;
    return false;
  }
  const double variance = cost / static_cast<double>(m - np);
  const Eigen::MatrixXd v = svd.matrixV() * s.cwiseInverse().asDiagonal();
  const Eigen::VectorXd sigma_scaled = (v.rowwise().squaredNorm() * variance).cwiseSqrt();
  const Eigen::VectorXd sigma = sigma_scaled.cwiseQuotient(scale);
  out.triad = unpack(x, order);
  const TriadCalibration sig = unpack(sigma, order);
  out.bias_sigma = sig.bias;
  out.matrix_sigma = sig.matrix;
  out.residual_rms = std::sqrt(cost / static_cast<double>(m));
  return true;
}

}  // namespace

StandFit fit_stand(const std::vector<StandPosition>& positions, const StandReference& reference, double t0, int order,
                   const StandFitLimits& limits) {
  StandFit fit;
  if (order < 0 || order > kMaxCalibrationOrder) {
    fit.reason = "the temperature order must be between 0 and " + std::to_string(kMaxCalibrationOrder);
    return fit;
  }
  std::vector<Eigen::Vector3d> g_raw, h_raw, g_true, h_true;
  std::vector<double> dts;
  for (const StandPosition& p : positions) {
    const SensorReadings truth = ideal_readings(p.attitude, reference.field, {}, reference.gravity_g);
    g_raw.push_back(p.g_raw);
    h_raw.push_back(p.h_raw);
    g_true.push_back(truth.g);
    h_true.push_back(truth.h);
    dts.push_back(p.temp_c - t0);
  }
  if (!fit_triad(order, g_raw, g_true, dts, limits, "accelerometer", fit.accelerometer, fit.reason) ||
      !fit_triad(order, h_raw, h_true, dts, limits, "magnetometer", fit.magnetometer, fit.reason))
    return fit;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d g = fit.accelerometer.triad.apply(g_raw[i], dts[i]);
    const Eigen::Vector3d h = fit.magnetometer.triad.apply(h_raw[i], dts[i]);
    PositionResidual res;
    res.gravity_g = g.norm() - reference.gravity_g;
    res.field_nt = h.norm() - reference.field.total;
    res.dip_deg =
        rad_to_deg(std::asin(std::clamp(g.dot(h) / (g.norm() * h.norm()), -1.0, 1.0))) - reference.field.dip_deg;
    fit.residuals.push_back(res);
  }
  fit.ok = true;
  return fit;
}

}  // namespace mwd
