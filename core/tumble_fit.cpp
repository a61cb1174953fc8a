#include "core/tumble_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/angles.hpp"

namespace mwd {

namespace {

// The parameter vector, per triad: b_0 .. b_order (3 each), the shape of K0
// (accelerometer: the 6 entries of a symmetric E, magnetometer: all 9 of E,
// K0 = k · (I + E) with k the start's common scale), then the scale drifts
// s_1 .. s_order (3 each).
struct Layout {
  int order = 0;
  bool symmetric = false;
  int shape() const { return symmetric ? 6 : 9; }
  int count() const { return 3 * (order + 1) + shape() + 3 * order; }
  int bias(int k) const { return 3 * k; }
  int e() const { return 3 * (order + 1); }
  int drift(int k) const { return e() + shape() + 3 * (k - 1); }  // k >= 1
};

// The symmetric shape's 6 entries: the diagonal, then (0,1), (0,2), (1,2).
constexpr int kSymRow[6] = {0, 1, 2, 0, 0, 1};
constexpr int kSymCol[6] = {0, 1, 2, 1, 2, 2};

TriadCalibration unpack(const Eigen::VectorXd& x, int offset, const Layout& l, double k) {
  TriadCalibration t;
  t.order = l.order;
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  if (l.symmetric) {
    for (int i = 0; i < 6; ++i) {
      e(kSymRow[i], kSymCol[i]) = x(offset + l.e() + i);
      e(kSymCol[i], kSymRow[i]) = x(offset + l.e() + i);
    }
  } else {
    for (int i = 0; i < 9; ++i) e(i / 3, i % 3) = x(offset + l.e() + i);
  }
  const Eigen::Matrix3d k0 = k * (Eigen::Matrix3d::Identity() + e);
  t.matrix[0] = k0;
  t.bias[0] = x.segment<3>(offset + l.bias(0));
  for (int o = 1; o <= l.order; ++o) {
    const auto i = static_cast<std::size_t>(o);
    t.bias[i] = x.segment<3>(offset + l.bias(o));
    t.matrix[i] = k0 * x.segment<3>(offset + l.drift(o)).asDiagonal();
  }
  return t;
}

// Centre and radius of the sphere through the points, by linear least
// squares (|p − c|² = R²  <=>  p·p = 2 c·p + (R² − c·c)).
bool sphere(const std::vector<Eigen::Vector3d>& p, Eigen::Vector3d& centre, double& radius) {
  const auto n = static_cast<Eigen::Index>(p.size());
  Eigen::MatrixXd a(n, 4);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& v = p[static_cast<std::size_t>(i)];
    a.row(i) << 2.0 * v.x(), 2.0 * v.y(), 2.0 * v.z(), 1.0;
    y(i) = v.squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 4) return false;
  const Eigen::Vector4d s = qr.solve(y);
  centre = s.head<3>();
  const double r2 = s(3) + centre.squaredNorm();
  if (!(r2 > 0.0)) return false;
  radius = std::sqrt(r2);
  return true;
}

class Problem {
 public:
  Problem(const std::vector<TumbleReading>& readings, const StandReference& ref, double t0, int order)
      : readings_(readings), ref_(ref), t0_(t0), acc_{order, true}, mag_{order, false} {}

  int parameters() const { return acc_.count() + mag_.count(); }
  int constraints() const { return 3 * static_cast<int>(readings_.size()); }
  const Layout& acc() const { return acc_; }
  const Layout& mag() const { return mag_; }
  double k_acc = 1.0, k_mag = 1.0;

  TriadCalibration accelerometer(const Eigen::VectorXd& x) const { return unpack(x, 0, acc_, k_acc); }
  TriadCalibration magnetometer(const Eigen::VectorXd& x) const { return unpack(x, acc_.count(), mag_, k_mag); }

  Eigen::VectorXd residuals(const Eigen::VectorXd& x) const {
    const TriadCalibration a = accelerometer(x), m = magnetometer(x);
    Eigen::VectorXd r(constraints());
    for (std::size_t i = 0; i < readings_.size(); ++i) {
      const double dt = readings_[i].temp_c - t0_;
      const Eigen::Vector3d g = a.apply(readings_[i].g_raw, dt), h = m.apply(readings_[i].h_raw, dt);
      const auto e = static_cast<Eigen::Index>(3 * i);
      r(e) = g.norm() - ref_.gravity_g;
      r(e + 1) = (h.norm() - ref_.field.total) / ref_.field.total;
      const double c = std::clamp(g.dot(h) / (g.norm() * h.norm()), -1.0, 1.0);
      r(e + 2) = std::asin(c) - deg_to_rad(ref_.field.dip_deg);
    }
    return r;
  }

  // Central differences, each step a small fraction of the parameter's own scale.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd j(constraints(), parameters());
    for (int p = 0; p < parameters(); ++p) {
      const double h = 1e-4 * typical(p);
      Eigen::VectorXd up = x, down = x;
      up(p) += h;
      down(p) -= h;
      j.col(p) = (residuals(up) - residuals(down)) / (2.0 * h);
    }
    return j;
  }

  // The size a parameter has: biases in counts, shapes as fractions, drifts per degree^k.
  double typical(int p) const {
    const bool is_acc = p < acc_.count();
    const Layout& l = is_acc ? acc_ : mag_;
    const int q = is_acc ? p : p - acc_.count();
    if (q < l.e()) return 1.0;
    if (q < l.e() + l.shape()) return 1e-3;
    const int k = (q - l.e() - l.shape()) / 3 + 1;
    return 1e-4 / std::pow(std::max(span_, 1.0), k - 1);
  }
  double span_ = 1.0;  // half the temperature range, for the drifts' scale

 private:
  const std::vector<TumbleReading>& readings_;
  StandReference ref_;
  double t0_;
  Layout acc_, mag_;
};

StandFit refuse(std::string why) {
  StandFit f;
  f.reason = std::move(why);
  return f;
}

void fill_sigmas(TriadEstimate& est, const Eigen::VectorXd& sigma, int offset, const Layout& l, double k) {
  est.bias_sigma[0] = sigma.segment<3>(offset + l.bias(0));
  Eigen::Matrix3d ms = Eigen::Matrix3d::Zero();
  if (l.symmetric) {
    for (int i = 0; i < 6; ++i) {
      ms(kSymRow[i], kSymCol[i]) = k * sigma(offset + l.e() + i);
      ms(kSymCol[i], kSymRow[i]) = k * sigma(offset + l.e() + i);
    }
  } else {
    for (int i = 0; i < 9; ++i) ms(i / 3, i % 3) = k * sigma(offset + l.e() + i);
  }
  est.matrix_sigma[0] = ms;
  for (int o = 1; o <= l.order; ++o) {
    const auto i = static_cast<std::size_t>(o);
    est.bias_sigma[i] = sigma.segment<3>(offset + l.bias(o));
    const Eigen::Vector3d ds = sigma.segment<3>(offset + l.drift(o));
    est.matrix_sigma[i] = est.triad.matrix[0].cwiseAbs() * ds.asDiagonal();
  }
}

}  // namespace

StandFit fit_tumble(const std::vector<TumbleReading>& readings, const StandReference& reference, double t0, int order,
                    const TumbleFitLimits& limits) {
  if (order < 0 || order > kMaxCalibrationOrder) return refuse("the temperature order must be 0 to 3");
  if (!(reference.gravity_g > 0.0) || !(reference.field.total > 0.0))
    return refuse("the reference gravity and field must be positive");
  Problem pb(readings, reference, t0, order);
  const int np = pb.parameters(), nc = pb.constraints();
  if (nc < np) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu readings give %d constraints for %d unknowns: at least %d readings are needed",
                  readings.size(), nc, np, (np + 2) / 3);
    return refuse(buf);
  }
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const TumbleReading& r : readings) {
    t_min = std::min(t_min, r.temp_c);
    t_max = std::max(t_max, r.temp_c);
  }
  pb.span_ = std::max(1.0, 0.5 * (t_max - t_min));

  // The start: each triad's sphere (its bias and common scale), K0 = k·I.
  std::vector<Eigen::Vector3d> gs, hs;
  for (const TumbleReading& r : readings) {
    gs.push_back(r.g_raw);
    hs.push_back(r.h_raw);
  }
  Eigen::Vector3d cg, ch;
  double rg = 0, rh = 0;
  if (!sphere(gs, cg, rg) || !sphere(hs, ch, rh))
    return refuse("the readings do not span the sphere: tumble the tool through every direction");
  pb.k_acc = reference.gravity_g / rg;
  pb.k_mag = reference.field.total / rh;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(np);
  x.segment<3>(pb.acc().bias(0)) = cg;
  x.segment<3>(pb.acc().count() + pb.mag().bias(0)) = ch;

  // Levenberg-Marquardt, with the columns scaled to their parameters' sizes.
  Eigen::VectorXd scale(np);
  for (int p = 0; p < np; ++p) scale(p) = pb.typical(p);
  Eigen::VectorXd r = pb.residuals(x);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < limits.max_iterations; ++it) {
    const Eigen::MatrixXd j = pb.jacobian(x) * scale.asDiagonal();
    const Eigen::MatrixXd jtj = j.transpose() * j;
    const Eigen::VectorXd jtr = j.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-12).matrix();
      const Eigen::VectorXd step = a.ldlt().solve(-jtr);
      const Eigen::VectorXd candidate = x + scale.cwiseProduct(step);
      const Eigen::VectorXd rc = pb.residuals(candidate);
      const double c = rc.squaredNorm();
      if (std::isfinite(c) && c < cost) {
        const double gain = (cost - c) / std::max(cost, 1e-300);
        x = candidate;
        r = rc;
        cost = c;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (gain < 1e-12 || step.norm() < 1e-10) converged = true;
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) {
      converged = true;  // no step lowers the cost: at the minimum (to rounding)
      break;
    }
    if (converged) break;
  }
  if (!converged) return refuse("the fit did not converge in " + std::to_string(it) + " iterations");

  StandFit out;
  const Eigen::MatrixXd j = pb.jacobian(x) * scale.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  const int rank = static_cast<int>((s.array() > s(0) * 1e-12).count());
  const double condition = s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
  for (TriadEstimate* e : {&out.accelerometer, &out.magnetometer}) {
    e->parameters = e == &out.accelerometer ? pb.acc().count() : pb.mag().count();
    e->rank = rank;
    e->condition = condition;
    e->iterations = it + 1;
  }
  if (rank < np || !(condition <= limits.max_condition)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the readings do not determine the model (rank %d of %d, condition %.3g, limit %.3g): tumble "
                  "through more directions%s",
                  rank, np, condition, limits.max_condition,
                  order > 0 ? ", at each temperature, or lower --order" : "");
    out.reason = buf;
    return out;
  }
  // One-sigma from the residual variance and (JᵀJ)⁻¹ = V S⁻² Vᵀ (scaled).
  const double variance = nc > np ? cost / (nc - np) : 0.0;
  const Eigen::MatrixXd v = svd.matrixV() * s.cwiseInverse().asDiagonal();
  const Eigen::VectorXd sigma = (v.rowwise().squaredNorm() * variance).cwiseSqrt().cwiseProduct(scale);

  out.accelerometer.triad = pb.accelerometer(x);
  out.magnetometer.triad = pb.magnetometer(x);
  fill_sigmas(out.accelerometer, sigma, 0, pb.acc(), pb.k_acc);
  fill_sigmas(out.magnetometer, sigma, pb.acc().count(), pb.mag(), pb.k_mag);
  double sg = 0, sh = 0;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(3 * i);
    PositionResidual pr;
    pr.gravity_g = r(e);
    pr.field_nt = r(e + 1) * reference.field.total;
    pr.dip_deg = rad_to_deg(r(e + 2));
    sg += pr.gravity_g * pr.gravity_g;
    sh += pr.field_nt * pr.field_nt;
    out.residuals.push_back(pr);
  }
  const double n = static_cast<double>(readings.size());
  out.accelerometer.residual_rms = std::sqrt(sg / n);
  out.magnetometer.residual_rms = std::sqrt(sh / n);
  out.ok = true;
  return out;
}

}  // namespace mwd
