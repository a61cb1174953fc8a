#include "core/normal_gravity.hpp"

#include <cmath>

#include "core/angles.hpp"

namespace mwd {

double normal_gravity_ms2(double latitude_deg, double height_m) noexcept {
  // WGS 84 defining and derived constants.
  constexpr double kGammaEquator = 9.7803253359;  // m/s^2
  constexpr double kSomiglianaK = 0.00193185265241;
  constexpr double kE2 = 0.00669437999013;  // first eccentricity squared
  constexpr double kA = 6378137.0;          // semi-major axis, m
  constexpr double kF = 1.0 / 298.257223563;
  constexpr double kM = 0.00344978650684;  // omega^2 a^2 b / GM
  const double s2 = std::pow(std::sin(deg_to_rad(latitude_deg)), 2);
  const double surface = kGammaEquator * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kE2 * s2);
  return surface *
         (1.0 - 2.0 / kA * (1.0 + kF + kM - 2.0 * kF * s2) * height_m + 3.0 * height_m * height_m / (kA * kA));
}

}  // namespace mwd
