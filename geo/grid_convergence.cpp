#include "geo/grid_convergence.hpp"

#include <GeographicLib/TransverseMercator.hpp>
#include <cmath>
#include <string>

namespace mwd::geo {

double utm_central_meridian_deg(int zone) {
  if (zone < 1 || zone > 60) throw GridConvergenceError("UTM zone must be 1..60, got " + std::to_string(zone));
  return -183.0 + 6.0 * zone;
}

double utm_grid_convergence_deg(double latitude_deg, double longitude_deg, UtmZone zone) {
  const double central_meridian = utm_central_meridian_deg(zone.number);
  if (!std::isfinite(latitude_deg) || !std::isfinite(longitude_deg))
    throw GridConvergenceError("latitude and longitude must be finite");
  if (latitude_deg < -80.0 || latitude_deg > 84.0) throw GridConvergenceError("UTM covers latitudes -80..84 degrees");
  if ((zone.hemisphere == Hemisphere::north && latitude_deg < 0.0) ||
      (zone.hemisphere == Hemisphere::south && latitude_deg > 0.0))
    throw GridConvergenceError("latitude is in the other hemisphere than the UTM zone");
  // Longitude relative to the central meridian, in [-180, 180).
  double offset = std::fmod(longitude_deg - central_meridian + 180.0, 360.0);
  if (offset < 0.0) offset += 360.0;
  offset -= 180.0;
  // Zones are 6 degrees wide; a site well outside its configured zone is a
  // configuration mistake, and the projection's accuracy falls off anyway.
  if (std::abs(offset) > 30.0)
    throw GridConvergenceError("the site is more than 30 degrees of longitude from zone " +
                               std::to_string(zone.number) + "'s central meridian");
  double easting = 0.0, northing = 0.0, convergence = 0.0, scale = 0.0;
  GeographicLib::TransverseMercator::UTM().Forward(central_meridian, latitude_deg, longitude_deg, easting, northing,
                                                   convergence, scale);
  return convergence;
}

}  // namespace mwd::geo
