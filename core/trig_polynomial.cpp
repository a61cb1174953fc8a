#include "core/trig_polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angles.hpp"

namespace mwd {

const char* to_string(TrigFitStatus s) noexcept {
  switch (s) {
    case TrigFitStatus::ok: return "ok";
    case TrigFitStatus::bad_order: return "order must be between 1 and 6";
    case TrigFitStatus::size_mismatch: return "angle and error counts differ";
    case TrigFitStatus::non_finite_input: return "an angle or error is NaN or infinite";
    case TrigFitStatus::too_few_angles: return "fewer distinct angles than coefficients (2N+1)";
    case TrigFitStatus::rank_deficient: return "design matrix is rank deficient";
    case TrigFitStatus::ill_conditioned: return "design matrix condition number exceeds the limit";
  }
  return "unknown";
}

void trig_design_row(double phi_deg, int order, double* row) noexcept {
  const double r = deg_to_rad(phi_deg);
  const double c1 = std::cos(r), s1 = std::sin(r);
  row[0] = 0.5;
  double c = c1, s = s1;
  for (int k = 1; k <= order; ++k) {
    row[2 * k - 1] = c;
    row[2 * k] = s;
    const double cn = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = cn;
  }
}

double TrigPolynomial::evaluate_deg(double phi_deg) const noexcept {
  if (order <= 0) return 0.0;
  std::array<double, kMaxTrigCoefficients> row;
  trig_design_row(phi_deg, order, row.data());
  double sum = 0.0;
  for (int i = 0; i < trig_coefficient_count(order); ++i) sum += row[i] * coefficients[i];
  return sum;
}

namespace {

// Counts distinct angles (circularly, within tol), stopping once `enough` are found.
int count_distinct_angles(std::span<const double> angles, int enough, double tol) noexcept {
  std::array<double, kMaxTrigCoefficients> seen{};
  int n = 0;
  for (double a : angles) {
    bool fresh = true;
    for (int i = 0; i < n && fresh; ++i) fresh = std::abs(angle_diff(a, seen[i])) > tol;
    if (fresh) {
      seen[n++] = a;
      if (n >= enough) break;
    }
  }
  return n;
}

// Singular values, largest first. The eigenvalues of R^T R give them cheaply
// and accurately while the design is well conditioned (relative error about
// eps * cond^2); past that, a Jacobi SVD of R itself gives the exact rank and
// condition that a refusal reports.
template <typename Small, typename SmallVec>
SmallVec singular_values(const Small& r) {
  const Eigen::SelfAdjointEigenSolver<Small> es(Small(r.transpose() * r), Eigen::EigenvaluesOnly);
  const auto& ev = es.eigenvalues();  // ascending
  const Eigen::Index n = ev.size();
  if (ev(0) > ev(n - 1) * 1e-12) {
    SmallVec sv(n);
    for (Eigen::Index i = 0; i < n; ++i) sv(i) = std::sqrt(ev(n - 1 - i));
    return sv;
  }
  return Eigen::JacobiSVD<Small>(r).singularValues();
}

// Fit on a design held in MatrixT (fixed maximum size or fully dynamic).
template <typename MatrixT>
void solve(std::span<const double> angles, std::span<const double> deltas, int order, const TrigFitLimits& limits,
           TrigFit& fit) {
  const Eigen::Index m = static_cast<Eigen::Index>(angles.size());
  const int n = trig_coefficient_count(order);
  // Augmented design [A | delta]: the QR's last column carries Q^T delta.
  MatrixT design(m, n + 1);
  std::array<double, kMaxTrigCoefficients> row;
  for (Eigen::Index i = 0; i < m; ++i) {
    trig_design_row(angles[static_cast<std::size_t>(i)], order, row.data());
    for (int j = 0; j < n; ++j) design(i, j) = row[j];
    design(i, n) = deltas[static_cast<std::size_t>(i)];
  }
  // The design is kept for the residuals; QR works on a copy.
  Eigen::HouseholderQR<MatrixT> qr(design);

  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTrigCoefficients, kMaxTrigCoefficients>;
  using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTrigCoefficients, 1>;
  const Small r = qr.matrixQR().topLeftCorner(n, n).template triangularView<Eigen::Upper>();

  // Singular values of R are those of the design: rank and condition.
  const SmallVec sv = singular_values<Small, SmallVec>(r);
  const double smax = sv(0);
  const double tol = limits.rank_tolerance > 0.0
                         ? limits.rank_tolerance
                         : static_cast<double>(std::max<Eigen::Index>(m, n)) * std::numeric_limits<double>::epsilon();
  int rank = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) rank += sv(i) > smax * tol;
  fit.rank = rank;
  fit.condition = sv(n - 1) > 0.0 ? smax / sv(n - 1) : std::numeric_limits<double>::infinity();
  if (rank < n) {
    fit.status = TrigFitStatus::rank_deficient;
    return;
  }
  if (!(fit.condition <= limits.max_condition)) {
    fit.status = TrigFitStatus::ill_conditioned;
    return;
  }
  // Full rank and well conditioned: back substitution R x = Q^T delta is exact enough.
  SmallVec x = qr.matrixQR().col(n).head(n);
  r.template triangularView<Eigen::Upper>().solveInPlace(x);
  fit.polynomial.order = order;
  for (int j = 0; j < n; ++j) fit.polynomial.coefficients[j] = x(j);

  double max_abs = 0.0, sum_sq = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const double res = design(i, n) - design.row(i).head(n).dot(x.transpose());
    max_abs = std::max(max_abs, std::abs(res));
    sum_sq += res * res;
  }
  fit.residual_max_abs = max_abs;
  fit.residual_rms = std::sqrt(sum_sq / static_cast<double>(m));
  fit.status = TrigFitStatus::ok;
}

}  // namespace

TrigFit fit_trig_polynomial(std::span<const double> angles_deg, std::span<const double> deltas_deg, int order,
                            const TrigFitLimits& limits) {
  TrigFit fit;
  fit.samples = angles_deg.size();
  if (order < kMinTrigOrder || order > kMaxTrigOrder) {
    fit.status = TrigFitStatus::bad_order;
    return fit;
  }
  if (angles_deg.size() != deltas_deg.size()) {
    fit.status = TrigFitStatus::size_mismatch;
    return fit;
  }
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    if (!std::isfinite(angles_deg[i]) || !std::isfinite(deltas_deg[i])) {
      fit.status = TrigFitStatus::non_finite_input;
      return fit;
    }
  }
  const int n = trig_coefficient_count(order);
  fit.distinct_angles = count_distinct_angles(angles_deg, n, limits.distinct_angle_tolerance_deg);
  // Rank and condition are still worth reporting for a design that is too
  // small, so a refused fit says how far off it was.
  const TrigFitStatus early = fit.distinct_angles < n ? TrigFitStatus::too_few_angles : TrigFitStatus::ok;
  if (angles_deg.size() < static_cast<std::size_t>(n)) {
    fit.status = TrigFitStatus::too_few_angles;
    return fit;
  }
  if (angles_deg.size() <= kSmallFitRows) {
    using Fixed = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, static_cast<int>(kSmallFitRows),
                                kMaxTrigCoefficients + 1>;
    solve<Fixed>(angles_deg, deltas_deg, order, limits, fit);
  } else {
    solve<Eigen::MatrixXd>(angles_deg, deltas_deg, order, limits, fit);
  }
  if (early != TrigFitStatus::ok) {
    fit.status = early;
    fit.polynomial = {};
  }
  return fit;
}

}  // namespace mwd
