// The seed's error model: a trigonometric polynomial of order N in the
// rotation (toolface) angle phi,
//   delta(phi) = a0/2 + sum_{k=1..N} (a_k cos k phi + b_k sin k phi),
// with coefficients stored in the paper's order a0, a1, b1, a2, b2, ...
// and its least-squares fit (METHOD.md items 1-3).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace mwd {

inline constexpr int kMinTrigOrder = 1;
inline constexpr int kMaxTrigOrder = 6;
inline constexpr int kMaxTrigCoefficients = 2 * kMaxTrigOrder + 1;

constexpr int trig_coefficient_count(int order) noexcept { return 2 * order + 1; }

struct TrigPolynomial {
  int order = 0;                                            // 0: no polynomial (evaluates to 0)
  std::array<double, kMaxTrigCoefficients> coefficients{};  // a0, a1, b1, a2, b2, ...

  double a0() const noexcept { return coefficients[0]; }
  double a(int k) const noexcept { return coefficients[static_cast<std::size_t>(2 * k - 1)]; }
  double b(int k) const noexcept { return coefficients[static_cast<std::size_t>(2 * k)]; }

  // delta(phi) in degrees for phi in degrees. One sin/cos pair; the
  // harmonics follow by the angle-addition recurrence. No allocation.
  double evaluate_deg(double phi_deg) const noexcept;
};

// Fills the design row [1/2, cos phi, sin phi, cos 2phi, ...] for one angle.
void trig_design_row(double phi_deg, int order, double* row) noexcept;

enum class TrigFitStatus : std::uint8_t {
  ok,
  bad_order,         // order outside 1..6
  size_mismatch,     // angle and delta counts differ
  non_finite_input,  // a NaN or infinite angle or delta
  too_few_angles,    // fewer than 2N+1 distinct angles
  rank_deficient,    // numerical rank below 2N+1
  ill_conditioned,   // condition number above the limit
};
const char* to_string(TrigFitStatus s) noexcept;

struct TrigFitLimits {
  // Refuse designs whose condition number (ratio of largest to smallest
  // singular value of the design) exceeds this. Evenly spread toolface
  // designs sit at sqrt(2) = 1.41 with the a0/2 column.
  double max_condition = 1e3;
  // Angles closer than this (circularly) count as the same angle.
  double distinct_angle_tolerance_deg = 1e-6;
  // A singular value below this fraction of the largest does not count
  // towards the rank; 0 means max(rows, columns) * machine epsilon, the
  // usual convention for numerical rank.
  double rank_tolerance = 0.0;
};

struct TrigFit {
  TrigFitStatus status = TrigFitStatus::bad_order;
  TrigPolynomial polynomial;  // valid only when status == ok
  std::size_t samples = 0;
  int distinct_angles = 0;  // counted up to 2N+1
  int rank = 0;
  double condition = 0.0;
  double residual_max_abs = 0.0;  // max |delta_i - delta(phi_i)|
  double residual_rms = 0.0;

  bool ok() const noexcept { return status == TrigFitStatus::ok; }
};

// Least squares through QR of the design and an SVD of its triangular
// factor: rank and condition are those of the design itself, and the normal
// matrix is never formed or inverted. Designs of up to kSmallFitRows rows
// (sector means) are solved without heap allocation.
inline constexpr std::size_t kSmallFitRows = 96;
TrigFit fit_trig_polynomial(std::span<const double> angles_deg, std::span<const double> deltas_deg, int order,
                            const TrigFitLimits& limits = {});

}  // namespace mwd
