// Grid convergence of a UTM zone: the angle from true north to grid north,
// for converting true azimuths to grid azimuths (grid = true - convergence).
// Computed with GeographicLib's TransverseMercator (k0 = 0.9996, WGS-84).
#pragma once

#include <stdexcept>

namespace mwd::geo {

enum class Hemisphere { north, south };

struct UtmZone {
  int number = 0;  // 1..60
  Hemisphere hemisphere = Hemisphere::north;
};

class GridConvergenceError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Central meridian of a UTM zone, degrees east: -183 + 6 * zone.
double utm_central_meridian_deg(int zone);

// Meridian convergence in degrees, positive where grid north lies east of
// true north (east of the central meridian in the northern hemisphere).
// The hemisphere only picks the false northing, which does not change the
// angle; it is checked against the latitude. Throws GridConvergenceError for
// a zone outside 1..60, a latitude outside -80..84 (UTM's limits, beyond which
// UPS applies), the wrong hemisphere, or a point more than 30 degrees of
// longitude from the central meridian.
double utm_grid_convergence_deg(double latitude_deg, double longitude_deg, UtmZone zone);

}  // namespace mwd::geo
