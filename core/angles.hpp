// Angle helpers: unit conversion, wrapping and circular means.
// Every angle that crosses a module boundary in mwdd is in degrees.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>

namespace mwd {

constexpr double deg_to_rad(double deg) noexcept { return deg * (std::numbers::pi / 180.0); }
constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

// Wraps to [0, 360).
inline double wrap_360(double deg) noexcept {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  // fmod of a tiny negative number plus 360 can round to exactly 360.
  return w >= 360.0 ? 0.0 : w;
}

// Wraps to [-180, 180).
inline double wrap_180(double deg) noexcept { return wrap_360(deg + 180.0) - 180.0; }

// Signed smallest difference a - b, in [-180, 180).
inline double angle_diff(double a_deg, double b_deg) noexcept { return wrap_180(a_deg - b_deg); }

// Running circular mean of angles in degrees. Adding and removing are O(1),
// so it serves both as an accumulator and as the sum behind a sliding window.
class CircularMean {
 public:
  void add(double deg) noexcept {
    const double r = deg_to_rad(deg);
    sum_cos_ += std::cos(r);
    sum_sin_ += std::sin(r);
    ++count_;
  }
  void add_unit(double c, double s) noexcept {
    sum_cos_ += c;
    sum_sin_ += s;
    ++count_;
  }
  void remove_unit(double c, double s) noexcept {
    sum_cos_ -= c;
    sum_sin_ -= s;
    --count_;
  }
  void clear() noexcept { *this = CircularMean{}; }

  std::size_t count() const noexcept { return count_; }
  // Mean direction in [0, 360); 0 when empty.
  double mean_deg() const noexcept { return count_ == 0 ? 0.0 : wrap_360(rad_to_deg(std::atan2(sum_sin_, sum_cos_))); }
  // Mean resultant length in [0, 1]: 1 when all angles agree, near 0 when spread evenly.
  double resultant_length() const noexcept {
    return count_ == 0 ? 0.0 : std::hypot(sum_cos_, sum_sin_) / static_cast<double>(count_);
  }

 private:
  double sum_cos_ = 0.0;
  double sum_sin_ = 0.0;
  std::size_t count_ = 0;
};

}  // namespace mwd
