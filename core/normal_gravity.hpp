// The normal gravity of the WGS 84 ellipsoid at a latitude and a height
// (Somigliana's closed formula, with the second-order height correction of
// NIMA TR8350.2, section 4): what a calibration stand's accelerometers read
// when its local gravity is not measured. It differs from 1 g (9.80665
// m/s^2) by up to 0.3 %, which a stand fit would otherwise put into the
// accelerometers' scale.
#pragma once

namespace mwd {

inline constexpr double kStandardGravityMs2 = 9.80665;

// m/s^2; latitude in degrees (geodetic), height in metres above the ellipsoid.
double normal_gravity_ms2(double latitude_deg, double height_m) noexcept;
// The same in g (standard gravity).
inline double normal_gravity_g(double latitude_deg, double height_m) noexcept {
  return normal_gravity_ms2(latitude_deg, height_m) / kStandardGravityMs2;
}

}  // namespace mwd
