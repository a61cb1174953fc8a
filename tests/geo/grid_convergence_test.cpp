// UTM grid convergence from GeographicLib, checked against the first-order
// spherical formula gamma = atan(tan(lon - lon0) * sin(lat)), which differs
// from the ellipsoidal value by a few thousandths of a degree inside a zone.
#include "geo/grid_convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using mwd::geo::Hemisphere;
using mwd::geo::UtmZone;

double first_order_convergence_deg(double lat_deg, double lon_deg, double lon0_deg) {
  constexpr double rad = std::numbers::pi / 180.0;
  return std::atan(std::tan((lon_deg - lon0_deg) * rad) * std::sin(lat_deg * rad)) / rad;
}

TEST(GridConvergence, CentralMeridians) {
  EXPECT_EQ(mwd::geo::utm_central_meridian_deg(1), -177.0);
  EXPECT_EQ(mwd::geo::utm_central_meridian_deg(31), 3.0);
  EXPECT_EQ(mwd::geo::utm_central_meridian_deg(60), 177.0);
  EXPECT_THROW(mwd::geo::utm_central_meridian_deg(0), mwd::geo::GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_central_meridian_deg(61), mwd::geo::GridConvergenceError);
}

TEST(GridConvergence, ZeroOnTheCentralMeridian) {
  EXPECT_NEAR(mwd::geo::utm_grid_convergence_deg(57.0, 3.0, {31, Hemisphere::north}), 0.0, 1e-12);
  EXPECT_NEAR(mwd::geo::utm_grid_convergence_deg(-33.0, 27.0, {35, Hemisphere::south}), 0.0, 1e-12);
}

TEST(GridConvergence, SignFollowsSideOfMeridianAndHemisphere) {
  const UtmZone north31{31, Hemisphere::north};
  const UtmZone south31{31, Hemisphere::south};
  EXPECT_GT(mwd::geo::utm_grid_convergence_deg(57.0, 5.0, north31), 0.0);   // east, north
  EXPECT_LT(mwd::geo::utm_grid_convergence_deg(57.0, 1.0, north31), 0.0);   // west, north
  EXPECT_LT(mwd::geo::utm_grid_convergence_deg(-20.0, 5.0, south31), 0.0);  // east, south
  EXPECT_GT(mwd::geo::utm_grid_convergence_deg(-20.0, 1.0, south31), 0.0);  // west, south
}

TEST(GridConvergence, MatchesTheFirstOrderFormulaAcrossZones) {
  struct Site {
    double lat, lon;
    UtmZone zone;
  };
  const Site sites[] = {
      {57.15, 2.10, {31, Hemisphere::north}},     // North Sea
      {61.00, 5.90, {31, Hemisphere::north}},     // zone edge
      {29.70, -95.40, {15, Hemisphere::north}},   // Houston
      {70.20, -148.50, {6, Hemisphere::north}},   // North Slope
      {-22.90, -43.20, {23, Hemisphere::south}},  // offshore Brazil
      {-25.00, 115.00, {50, Hemisphere::south}},  // Western Australia
      {24.50, 54.40, {40, Hemisphere::north}},    // Abu Dhabi
  };
  for (const Site& s : sites) {
    const double lon0 = mwd::geo::utm_central_meridian_deg(s.zone.number);
    const double expected = first_order_convergence_deg(s.lat, s.lon, lon0);
    const double gamma = mwd::geo::utm_grid_convergence_deg(s.lat, s.lon, s.zone);
    // Within 3 degrees of the meridian the ellipsoidal terms stay below 0.01 deg.
    EXPECT_NEAR(gamma, expected, 0.01) << s.lat << ", " << s.lon;
    EXPECT_GT(std::abs(gamma), 0.1) << "sites are chosen off the central meridian";
  }
}

TEST(GridConvergence, LongitudeWrapsAroundTheAntimeridian) {
  // Zone 60's central meridian is 177 E; 179.5 E and -180.5 (= 179.5 E) agree.
  const UtmZone zone60{60, Hemisphere::south};
  EXPECT_NEAR(mwd::geo::utm_grid_convergence_deg(-40.0, 179.5, zone60),
              mwd::geo::utm_grid_convergence_deg(-40.0, -180.5, zone60), 1e-9);
}

TEST(GridConvergence, RefusesWhatUtmDoesNotCover) {
  using mwd::geo::GridConvergenceError;
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(85.0, 3.0, {31, Hemisphere::north}), GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(-81.0, 3.0, {31, Hemisphere::south}), GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(-10.0, 3.0, {31, Hemisphere::north}), GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(10.0, 3.0, {31, Hemisphere::south}), GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(10.0, 60.0, {31, Hemisphere::north}), GridConvergenceError);
  EXPECT_THROW(mwd::geo::utm_grid_convergence_deg(10.0, 3.0, {0, Hemisphere::north}), GridConvergenceError);
}

}  // namespace
