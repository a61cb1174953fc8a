// A tool's own sensor calibration, per triad (accelerometers, fluxgates):
//
//   calibrated = K(T) · (raw − b(T))
//
// raw in counts (decimals allowed: stand readings are averages), b in counts,
// K a full 3×3 matrix in g or nT per count that carries scale,
// non-orthogonality and the sensor block's alignment in the tool, and maps
// counts straight into the tool frame of docs/frames.md (x high side at
// toolface 0, y right, z downhole). Every coefficient is a polynomial in the
// tool's temperature about a reference temperature T0:
//
//   b(T) = Σ b_k (T − T0)^k,   K(T) = Σ K_k (T − T0)^k,   k = 0 .. order.
//
// docs/calibration.md states the conventions. Applying it allocates nothing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "core/calibration_qc.hpp"

namespace mwd {

struct SensorCalibration;  // core/calibration.hpp: the inline offset, scale and axis keys

// The highest temperature order a calibration may have: a stand run at four
// temperatures at the most determines a cubic.
inline constexpr int kMaxCalibrationOrder = 3;

// The largest condition number (largest over smallest singular value) a
// triad's K may have anywhere in the valid range. A sound K is a scale times
// a near-rotation: its condition is 1 plus the relative spread of the axes'
// gains and the non-orthogonality, about 1.02 for a real tool; 10 means axes
// whose gains differ tenfold or that are nearly coplanar, which no sensor
// repair can hide. (The determinant says nothing here: about 1e-13 for an
// accelerometer in g per count.)
inline constexpr double kMaxCalibrationCondition = 10.0;

// One triad's coefficients.
struct TriadCalibration {
  int order = 0;  // 0 .. kMaxCalibrationOrder
  std::array<Eigen::Vector3d, kMaxCalibrationOrder + 1> bias{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  std::array<Eigen::Matrix3d, kMaxCalibrationOrder + 1> matrix{
      {Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()}};

  // dt = T − T0.
  Eigen::Vector3d bias_at(double dt) const noexcept;
  Eigen::Matrix3d matrix_at(double dt) const noexcept;
  Eigen::Vector3d apply(const Eigen::Vector3d& raw, double dt) const noexcept {
    return matrix_at(dt) * (raw - bias_at(dt));
  }
};

// What is wrong with a calibration, in core's own terms; the file reader maps
// it to the file's key (tools and daemon).
struct CalibrationProblem {
  enum class Kind : std::uint8_t {
    not_finite,         // a coefficient, a temperature or a residual is NaN or infinite
    empty_range,        // the valid temperature range is empty (min >= max)
    bad_order,          // order outside 0 .. kMaxCalibrationOrder
    badly_conditioned,  // K's condition number exceeds kMaxCalibrationCondition at `temperature_c`
  };
  enum class Triad : std::uint8_t { none, accelerometer, magnetometer };
  Kind kind = Kind::not_finite;
  Triad triad = Triad::none;
  double temperature_c = 0.0;  // badly_conditioned: where
  double value = 0.0;          // badly_conditioned: the condition number there; bad_order: the order
  std::string what;            // not_finite: which number, e.g. "accelerometer bias[1]"
};
std::string to_string(const CalibrationProblem& p);
const char* to_string(CalibrationProblem::Triad t) noexcept;

// The calibration in force: both triads with what identifies the file.
struct ToolCalibration {
  // A file (docs/calibration.md) or the order-0 inline keys of mwdd.toml,
  // which have no serial, no dates and no temperature range.
  enum class Source : std::uint8_t { configuration, file };
  Source source = Source::file;
  std::string id;                  // the calibration's id (the file's), shown in STATUS and every survey record
  std::string serial;              // the tool's serial number
  std::string made_utc;            // when it was made, RFC 3339
  std::string valid_until;         // the last day it may be used, YYYY-MM-DD
  std::string made_by;             // what made it (mwdctl calibrate-tool, a vendor's import, ...)
  double reference_temp_c = 25.0;  // T0
  double temp_min_c = 25.0;        // the valid range, inclusive
  double temp_max_c = 25.0;
  TriadCalibration accelerometer;  // counts -> g
  TriadCalibration magnetometer;   // counts -> nT
  // The fit's residuals (RMS over the stand positions), as the file states them.
  double residual_gravity_g = 0.0;
  double residual_field_nt = 0.0;
  double residual_dip_deg = 0.0;
  // The end of the valid-until day (its next midnight, UTC, ns since the
  // Unix epoch), set by whoever reads valid_until; none: never expires.
  std::int64_t valid_until_end_utc_ns = std::numeric_limits<std::int64_t>::max();

  bool in_range(double temp_c) const noexcept { return temp_c >= temp_min_c && temp_c <= temp_max_c; }
  Eigen::Vector3d gravity(const Eigen::Vector3d& raw, double temp_c) const noexcept {
    return accelerometer.apply(raw, temp_c - reference_temp_c);
  }
  Eigen::Vector3d field(const Eigen::Vector3d& raw, double temp_c) const noexcept {
    return magnetometer.apply(raw, temp_c - reference_temp_c);
  }

  // One sample in the tool frame. temp_c is the tool's temperature, NaN when
  // the link gave none (the reference temperature is then used); utc_ns the
  // sample's time. No allocation.
  CalibrationQc qc(double temp_c, std::int64_t utc_ns) const noexcept;

  // The first problem found, or none. The condition number is tested at 65
  // temperatures spread evenly over the valid range, its ends included.
  std::optional<CalibrationProblem> check() const;
  // Throws std::invalid_argument with to_string(problem).
  void validate() const;
};

// The inline keys of mwdd.toml as the order-0 calibration they are:
// K = P · diag(scale), b = offset, with P the axis map's signed permutation,
// so that K · (raw − b) gives exactly the bits the offset, scale and map give.
// Its id is "config-" and the CRC-32 of its coefficients, so that a saved
// fit made under other inline values is recognised as such.
ToolCalibration order_zero_calibration(const SensorCalibration& inline_keys);

// The largest over the smallest singular value of m (infinity when singular).
double condition_number(const Eigen::Matrix3d& m) noexcept;

// A calibration given in the forward form, as vendors write it: for each
// triad, raw = A(T) · v + c(T), with v the true vector in the tool frame (or in
// the ISCWSA frame, see below) and A, c polynomials in T − T0.
struct ForwardTriad {
  int order = 0;
  std::array<Eigen::Vector3d, kMaxCalibrationOrder + 1> offset{
      {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}};
  std::array<Eigen::Matrix3d, kMaxCalibrationOrder + 1> matrix{
      {Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()}};
  Eigen::Vector3d offset_at(double dt) const noexcept;
  Eigen::Matrix3d matrix_at(double dt) const noexcept;
};

enum class ForwardAxes : std::uint8_t {
  tool,    // v in docs/frames.md's tool frame
  iscwsa,  // v in the ISCWSA frame (x lateral left, y high side, z downhole)
};

// The inverse of a forward triad over [t_min, t_max] about t0: b(T) = c(T)
// exactly; K(T) = A(T)^-1 (in the tool frame) is not a polynomial when A
// varies with temperature, so K's coefficients of `order` are fitted to it by
// least squares at 65 temperatures over the range. `max_error` receives the
// largest ‖K(T)·A(T) − I‖ (Frobenius) over those temperatures: 0 up to
// rounding when A is constant.
struct InvertedTriad {
  TriadCalibration triad;
  double max_error = 0.0;
};
std::optional<InvertedTriad> invert_forward(const ForwardTriad& forward, ForwardAxes axes, double t0, double t_min,
                                            double t_max, int order);

}  // namespace mwd
