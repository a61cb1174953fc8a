#include "core/tool_calibration.hpp"

#include "core/calibration.hpp"
#include "core/crc32.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace mwd {

namespace {

// Temperatures at which a range is sampled: the ends and 63 between.
constexpr int kRangeSamples = 65;

double sample_temperature(double t_min, double t_max, int j) noexcept {
  return t_min + (t_max - t_min) * static_cast<double>(j) / static_cast<double>(kRangeSamples - 1);
}

template <typename Coefficients>
auto polynomial_at(const Coefficients& c, int order, double dt) noexcept {
  // Horner's rule from the highest order down (an order out of range, which
  // check() refuses, is clamped rather than read past the array).
  order = std::clamp(order, 0, kMaxCalibrationOrder);
  auto v = c[static_cast<std::size_t>(order)].eval();
  for (int k = order - 1; k >= 0; --k) v = (v * dt + c[static_cast<std::size_t>(k)]).eval();
  return v;
}

// Tool frame from the ISCWSA frame: tool x = +ISCWSA y, tool y = −ISCWSA x,
// tool z = ISCWSA z (docs/frames.md).
Eigen::Matrix3d tool_from_iscwsa() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  return m;
}

std::optional<CalibrationProblem> check_triad(const TriadCalibration& t, CalibrationProblem::Triad which,
                                              const ToolCalibration& cal) {
  CalibrationProblem p;
  p.triad = which;
  if (t.order < 0 || t.order > kMaxCalibrationOrder) {
    p.kind = CalibrationProblem::Kind::bad_order;
    p.value = t.order;
    return p;
  }
  for (int k = 0; k <= t.order; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!t.bias[i].allFinite() || !t.matrix[i].allFinite()) {
      p.kind = CalibrationProblem::Kind::not_finite;
      p.what =
          std::string(to_string(which)) + (t.bias[i].allFinite() ? " matrix[" : " bias[") + std::to_string(k) + "]";
      return p;
    }
  }
  for (int j = 0; j < kRangeSamples; ++j) {
    const double temp = sample_temperature(cal.temp_min_c, cal.temp_max_c, j);
    const double c = condition_number(t.matrix_at(temp - cal.reference_temp_c));
    if (!(c <= kMaxCalibrationCondition)) {
      p.kind = CalibrationProblem::Kind::badly_conditioned;
      p.temperature_c = temp;
      p.value = c;
      return p;
    }
  }
  return std::nullopt;
}

}  // namespace

Eigen::Vector3d TriadCalibration::bias_at(double dt) const noexcept { return polynomial_at(bias, order, dt); }
Eigen::Matrix3d TriadCalibration::matrix_at(double dt) const noexcept { return polynomial_at(matrix, order, dt); }
Eigen::Vector3d ForwardTriad::offset_at(double dt) const noexcept { return polynomial_at(offset, order, dt); }
Eigen::Matrix3d ForwardTriad::matrix_at(double dt) const noexcept { return polynomial_at(matrix, order, dt); }

CalibrationQc ToolCalibration::qc(double temp_c, std::int64_t utc_ns) const noexcept {
  CalibrationQc q;
  q.temperature_known = std::isfinite(temp_c);
  q.temperature_c = q.temperature_known ? temp_c : reference_temp_c;
  q.out_of_range = q.temperature_known && source == Source::file && !in_range(temp_c);
  q.expired = utc_ns >= valid_until_end_utc_ns;
  return q;
}

ToolCalibration order_zero_calibration(const SensorCalibration& inline_keys) {
  ToolCalibration c;
  c.source = ToolCalibration::Source::configuration;
  c.made_by = "mwdd.toml [calibration] offset, scale and axes";
  // Unbounded: an order-0 calibration is the same at every temperature.
  c.temp_min_c = -std::numeric_limits<double>::infinity();
  c.temp_max_c = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d map = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) map.col(i) = inline_keys.axes.apply(Eigen::Vector3d::Unit(i));
  const auto triad = [&](const AxisCalibration& a) {
    TriadCalibration t;
    t.bias[0] = a.offset;
    t.matrix[0] = map * a.scale.asDiagonal();
    return t;
  };
  c.accelerometer = triad(inline_keys.accelerometer);
  c.magnetometer = triad(inline_keys.magnetometer);
  std::string bytes;  // the coefficients' bytes, for the id
  for (const TriadCalibration* t : {&c.accelerometer, &c.magnetometer}) {
    bytes.append(reinterpret_cast<const char*>(t->bias[0].data()), sizeof(double) * 3);
    bytes.append(reinterpret_cast<const char*>(t->matrix[0].data()), sizeof(double) * 9);
  }
  char id[24];
  std::snprintf(id, sizeof id, "config-%08x", static_cast<unsigned>(crc32(bytes)));
  c.id = id;
  return c;
}

double condition_number(const Eigen::Matrix3d& m) noexcept {
  if (!m.allFinite()) return std::numeric_limits<double>::infinity();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m);
  const Eigen::Vector3d s = svd.singularValues();  // descending
  if (!(s[2] > 0.0)) return std::numeric_limits<double>::infinity();
  return s[0] / s[2];
}

const char* to_string(CalibrationProblem::Triad t) noexcept {
  switch (t) {
    case CalibrationProblem::Triad::accelerometer: return "accelerometer";
    case CalibrationProblem::Triad::magnetometer: return "magnetometer";
    case CalibrationProblem::Triad::none: break;
  }
  return "calibration";
}

std::string to_string(const CalibrationProblem& p) {
  char buf[160];
  switch (p.kind) {
    case CalibrationProblem::Kind::not_finite: return p.what + " is not a finite number";
    case CalibrationProblem::Kind::empty_range:
      return "the valid temperature range is empty (its minimum is not below its maximum)";
    case CalibrationProblem::Kind::bad_order:
      std::snprintf(buf, sizeof buf, "%s temperature order %g is not between 0 and %d", to_string(p.triad), p.value,
                    kMaxCalibrationOrder);
      return buf;
    case CalibrationProblem::Kind::badly_conditioned:
      std::snprintf(buf, sizeof buf, "%s matrix K is badly conditioned at %.1f degC (condition number %.3g, limit %g)",
                    to_string(p.triad), p.temperature_c, p.value, kMaxCalibrationCondition);
      return buf;
  }
  return "bad calibration";
}

std::optional<CalibrationProblem> ToolCalibration::check() const {
  const auto number = [](const char* what) {
    CalibrationProblem p;
    p.kind = CalibrationProblem::Kind::not_finite;
    p.what = what;
    return p;
  };
  if (!std::isfinite(reference_temp_c)) return number("the reference temperature");
  if (!std::isfinite(temp_min_c)) return number("the valid range's minimum temperature");
  if (!std::isfinite(temp_max_c)) return number("the valid range's maximum temperature");
  if (!std::isfinite(residual_gravity_g)) return number("the gravity residual");
  if (!std::isfinite(residual_field_nt)) return number("the field residual");
  if (!std::isfinite(residual_dip_deg)) return number("the dip residual");
  if (!(temp_min_c < temp_max_c)) {
    CalibrationProblem p;
    p.kind = CalibrationProblem::Kind::empty_range;
    return p;
  }
  if (auto p = check_triad(accelerometer, CalibrationProblem::Triad::accelerometer, *this)) return p;
  return check_triad(magnetometer, CalibrationProblem::Triad::magnetometer, *this);
}

void ToolCalibration::validate() const {
  if (const auto p = check()) throw std::invalid_argument(to_string(*p));
}

std::optional<InvertedTriad> invert_forward(const ForwardTriad& forward, ForwardAxes axes, double t0, double t_min,
                                            double t_max, int order) {
  if (order < 0 || order > kMaxCalibrationOrder || forward.order < 0 || forward.order > kMaxCalibrationOrder)
    return std::nullopt;
  if (!(t_min <= t_max) || !std::isfinite(t0) || !std::isfinite(t_min) || !std::isfinite(t_max)) return std::nullopt;
  if (order > 0 && !(t_min < t_max)) return std::nullopt;  // one temperature fixes no slope
  // raw = A·v + c with v = P·v_tool: A_tool = A·P, and K = A_tool^-1.
  const Eigen::Matrix3d p =
      axes == ForwardAxes::iscwsa ? Eigen::Matrix3d(tool_from_iscwsa().transpose()) : Eigen::Matrix3d::Identity();

  // K(T) sampled over the range, fitted by least squares in u = dt / scale
  // (scaled so that the powers stay near 1 and the solve well conditioned).
  const double scale = std::max({std::abs(t_min - t0), std::abs(t_max - t0), 1.0});
  Eigen::MatrixXd design(kRangeSamples, order + 1);
  Eigen::MatrixXd target(kRangeSamples, 9);
  std::array<Eigen::Matrix3d, kRangeSamples> forward_at;
  for (int j = 0; j < kRangeSamples; ++j) {
    const double dt = sample_temperature(t_min, t_max, j) - t0;
    const Eigen::Matrix3d a = forward.matrix_at(dt) * p;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
    if (!a.allFinite() || !lu.isInvertible()) return std::nullopt;
    forward_at[static_cast<std::size_t>(j)] = a;
    const Eigen::Matrix3d k = lu.inverse();
    for (int e = 0; e < 9; ++e) target(j, e) = k(e / 3, e % 3);
    const double u = dt / scale;
    for (int c = 0; c <= order; ++c) design(j, c) = std::pow(u, c);
  }
  const Eigen::MatrixXd coef = design.colPivHouseholderQr().solve(target);

  InvertedTriad out;
  out.triad.order = std::max(order, forward.order);
  for (int c = 0; c <= out.triad.order; ++c) {
    const auto i = static_cast<std::size_t>(c);
    out.triad.bias[i] = c <= forward.order ? forward.offset[i] : Eigen::Vector3d::Zero();
    Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
    if (c <= order) {
      const double unscale = std::pow(scale, -c);
      for (int e = 0; e < 9; ++e) k(e / 3, e % 3) = coef(c, e) * unscale;
    }
    out.triad.matrix[i] = k;
  }
  for (int j = 0; j < kRangeSamples; ++j) {
    const double dt = sample_temperature(t_min, t_max, j) - t0;
    const double err =
        (out.triad.matrix_at(dt) * forward_at[static_cast<std::size_t>(j)] - Eigen::Matrix3d::Identity()).norm();
    out.max_error = std::max(out.max_error, err);
  }
  return out;
}

}  // namespace mwd
