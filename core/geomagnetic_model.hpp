// The reference geomagnetic field at a site: the World Magnetic Model
// (WMM2025, NOAA/NCEI, public domain) evaluated from its coefficient file.
//
// We evaluate the spherical-harmonic model ourselves rather than through
// GeographicLib's MagneticModel: that class needs the coefficients converted
// to its own binary format and a data directory at run time, while the WMM's
// own .COF text is 90 lines we can parse here, embed in the binaries and test
// against NOAA's published values. The method is the one in the WMM technical
// report: geodetic (WGS-84) to geocentric spherical coordinates, Schmidt
// semi-normalised associated Legendre functions to degree 12, secular
// variation g(t) = g + (t - epoch) * gdot, and the field rotated back to the
// geodetic north-east-down frame.
//
// Pure computation: the caller reads the .COF file and passes its text.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mwd {

inline constexpr int kGeomagneticMaxDegree = 12;

// Bad coefficient text, or a position the model cannot be evaluated at.
class GeomagneticModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Gauss coefficients in nT and nT/year, indexed [n][m]; h[n][0] is unused.
struct GeomagneticModel {
  std::string name;          // "WMM-2025"
  std::string release_date;  // as printed in the file's header
  double epoch = 0.0;        // decimal year of the coefficients, 2025.0
  double valid_until = 0.0;  // epoch + 5 years (the WMM's stated life)
  int max_degree = 0;
  using Table = std::array<std::array<double, kGeomagneticMaxDegree + 1>, kGeomagneticMaxDegree + 1>;
  Table g{}, h{}, g_dot{}, h_dot{};
};

// Parses the text of a WMM .COF file. Every (n, m) up to the highest degree
// present must appear exactly once. Throws GeomagneticModelError, naming the line.
GeomagneticModel parse_wmm_coefficients(std::string_view cof_text);

struct GeodeticPosition {
  double latitude_deg = 0.0;   // WGS-84 geodetic, [-90, 90]
  double longitude_deg = 0.0;  // east positive
  double height_km = 0.0;      // above the WGS-84 ellipsoid
};

struct GeomagneticField {
  double north_nt = 0.0;         // X
  double east_nt = 0.0;          // Y
  double down_nt = 0.0;          // Z
  double horizontal_nt = 0.0;    // H
  double total_nt = 0.0;         // F
  double inclination_deg = 0.0;  // dip, positive down
  double declination_deg = 0.0;  // east of true north, (-180, 180]
  double decimal_year = 0.0;
  // False when the date lies outside the model's life [epoch, valid_until]:
  // the secular variation is then extrapolated and the error grows.
  bool date_in_validity = true;
  std::string warning;  // empty, or why the value should not be trusted
};

// Throws GeomagneticModelError for a latitude outside [-90, 90] or
// non-finite input; a date outside the model's life only sets the warning.
GeomagneticField evaluate_geomagnetic_field(const GeomagneticModel& model, const GeodeticPosition& position,
                                            double decimal_year);

}  // namespace mwd
