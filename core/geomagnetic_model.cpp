#include "core/geomagnetic_model.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/angles.hpp"

namespace mwd {

namespace {

// WGS-84 ellipsoid and the model's reference sphere, in km.
constexpr double kWgs84SemiMajorKm = 6378.137;
constexpr double kWgs84Flattening = 1.0 / 298.257223563;
constexpr double kWgs84EccentricitySq = kWgs84Flattening * (2.0 - kWgs84Flattening);
constexpr double kReferenceRadiusKm = 6371.2;
// The WMM's life: five years from its epoch.
constexpr double kModelLifeYears = 5.0;

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

[[noreturn]] void fail(std::size_t line_number, const std::string& reason) {
  throw GeomagneticModelError("coefficient file line " + std::to_string(line_number) + ": " + reason);
}

// Built with append: GCC 12 gives a false -Wrestrict for "'" + std::string(...).
std::string quoted(std::string_view field, std::string_view what) {
  std::string text = "'";
  text.append(field).append("' ").append(what);
  return text;
}

double parse_number(std::string_view field, std::size_t line_number) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || end != field.data() + field.size() || !std::isfinite(value))
    fail(line_number, quoted(field, "is not a number"));
  return value;
}

int parse_index(std::string_view field, std::size_t line_number) {
  int value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || end != field.data() + field.size())
    fail(line_number, quoted(field, "is not a whole number"));
  return value;
}

}  // namespace

GeomagneticModel parse_wmm_coefficients(std::string_view text) {
  GeomagneticModel model;
  bool have_header = false;
  bool terminated = false;
  std::array<std::array<bool, kGeomagneticMaxDegree + 1>, kGeomagneticMaxDegree + 1> seen{};
  std::size_t line_number = 0;
  while (!text.empty() && !terminated) {
    const std::size_t eol = text.find('\n');
    const std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_number;
    const auto fields = split_fields(line);
    if (fields.empty()) continue;
    if (!have_header) {
      // "    2025.0            WMM-2025     11/13/2024"
      if (fields.size() < 2) fail(line_number, "expected the header 'EPOCH NAME [DATE]'");
      model.epoch = parse_number(fields[0], line_number);
      model.name = std::string(fields[1]);
      if (fields.size() > 2) model.release_date = std::string(fields[2]);
      model.valid_until = model.epoch + kModelLifeYears;
      have_header = true;
      continue;
    }
    // The file ends with lines of 9s.
    if (fields[0].starts_with("9999")) {
      terminated = true;
      continue;
    }
    if (fields.size() != 6) fail(line_number, "expected 'n m g h gdot hdot'");
    const int n = parse_index(fields[0], line_number);
    const int m = parse_index(fields[1], line_number);
    if (n < 1 || n > kGeomagneticMaxDegree || m < 0 || m > n)
      fail(line_number, "degree " + std::to_string(n) + " order " + std::to_string(m) +
                            " is outside 1 <= n <= " + std::to_string(kGeomagneticMaxDegree) + ", 0 <= m <= n");
    if (seen[n][m]) fail(line_number, "n=" + std::to_string(n) + " m=" + std::to_string(m) + " given twice");
    seen[n][m] = true;
    model.g[n][m] = parse_number(fields[2], line_number);
    model.h[n][m] = parse_number(fields[3], line_number);
    model.g_dot[n][m] = parse_number(fields[4], line_number);
    model.h_dot[n][m] = parse_number(fields[5], line_number);
    if (n > model.max_degree) model.max_degree = n;
  }
  if (!have_header) throw GeomagneticModelError("coefficient file is empty");
  if (model.max_degree == 0) throw GeomagneticModelError("coefficient file has no coefficients");
  for (int n = 1; n <= model.max_degree; ++n)
    for (int m = 0; m <= n; ++m)
      if (!seen[n][m])
        throw GeomagneticModelError("coefficient file lacks n=" + std::to_string(n) + " m=" + std::to_string(m));
  return model;
}

GeomagneticField evaluate_geomagnetic_field(const GeomagneticModel& model, const GeodeticPosition& position,
                                            double decimal_year) {
  if (!std::isfinite(position.latitude_deg) || !std::isfinite(position.longitude_deg) ||
      !std::isfinite(position.height_km) || !std::isfinite(decimal_year))
    throw GeomagneticModelError("position and date must be finite numbers");
  if (position.latitude_deg < -90.0 || position.latitude_deg > 90.0)
    throw GeomagneticModelError("latitude must be within -90..90 degrees");
  if (position.height_km <= -kWgs84SemiMajorKm / 2.0) throw GeomagneticModelError("height is far below the ellipsoid");
  if (model.max_degree < 1 || model.max_degree > kGeomagneticMaxDegree)
    throw GeomagneticModelError("model has no coefficients");

  // At a pole the spherical east component divides by cos(latitude) = 0 and
  // "north" has no direction; step just off it (1e-9 deg is about 0.1 mm).
  constexpr double kPoleLimitDeg = 90.0 - 1e-9;
  const double lat_deg = std::clamp(position.latitude_deg, -kPoleLimitDeg, kPoleLimitDeg);

  // Geodetic to geocentric spherical (WMM report, eq. 7-8).
  const double lat = deg_to_rad(lat_deg);
  const double lon = deg_to_rad(position.longitude_deg);
  const double sin_lat = std::sin(lat);
  const double cos_lat = std::cos(lat);
  const double prime_vertical_km = kWgs84SemiMajorKm / std::sqrt(1.0 - kWgs84EccentricitySq * sin_lat * sin_lat);
  const double p = (prime_vertical_km + position.height_km) * cos_lat;
  const double z = (prime_vertical_km * (1.0 - kWgs84EccentricitySq) + position.height_km) * sin_lat;
  const double r = std::hypot(p, z);
  const double lat_c = std::asin(z / r);  // geocentric latitude

  // Schmidt semi-normalised P[n][m](cos theta) and dP/dtheta, theta the
  // geocentric colatitude, by the standard recursions in n.
  const int degree = model.max_degree;
  const double cos_theta = std::sin(lat_c);
  const double sin_theta = std::cos(lat_c);
  GeomagneticModel::Table legendre{}, legendre_dtheta{};
  legendre[0][0] = 1.0;
  for (int n = 1; n <= degree; ++n) {
    // Sectoral term from the one below; m = 0 to 1 changes normalisation.
    const double sectoral = n == 1 ? 1.0 : std::sqrt((2.0 * n - 1.0) / (2.0 * n));
    legendre[n][n] = sectoral * sin_theta * legendre[n - 1][n - 1];
    legendre_dtheta[n][n] = sectoral * (cos_theta * legendre[n - 1][n - 1] + sin_theta * legendre_dtheta[n - 1][n - 1]);
    for (int m = 0; m < n; ++m) {
      const double denominator = std::sqrt(static_cast<double>(n * n - m * m));
      const double back = std::sqrt(static_cast<double>((n - 1) * (n - 1) - m * m));
      const double two_back = n >= 2 ? legendre[n - 2][m] : 0.0;
      const double two_back_dtheta = n >= 2 ? legendre_dtheta[n - 2][m] : 0.0;
      legendre[n][m] = ((2.0 * n - 1.0) * cos_theta * legendre[n - 1][m] - back * two_back) / denominator;
      legendre_dtheta[n][m] =
          ((2.0 * n - 1.0) * (cos_theta * legendre_dtheta[n - 1][m] - sin_theta * legendre[n - 1][m]) -
           back * two_back_dtheta) /
          denominator;
    }
  }

  // Field in the geocentric north-east-down frame (WMM report, eq. 10).
  const double dt = decimal_year - model.epoch;
  const double radius_ratio = kReferenceRadiusKm / r;
  double north_c = 0.0, east_c = 0.0, down_c = 0.0;
  double ratio_power = radius_ratio * radius_ratio;  // (a/r)^(n+2), starting at n = 0
  for (int n = 1; n <= degree; ++n) {
    ratio_power *= radius_ratio;
    double north_n = 0.0, east_n = 0.0, down_n = 0.0;
    for (int m = 0; m <= n; ++m) {
      const double g = model.g[n][m] + dt * model.g_dot[n][m];
      const double h = model.h[n][m] + dt * model.h_dot[n][m];
      const double cos_ml = std::cos(m * lon);
      const double sin_ml = std::sin(m * lon);
      const double in_phase = g * cos_ml + h * sin_ml;
      // d/d(latitude) = -d/d(colatitude).
      north_n += in_phase * legendre_dtheta[n][m];
      east_n += m * (g * sin_ml - h * cos_ml) * legendre[n][m];
      down_n -= (n + 1) * in_phase * legendre[n][m];
    }
    north_c += ratio_power * north_n;
    east_c += ratio_power * east_n;
    down_c += ratio_power * down_n;
  }
  east_c /= std::cos(lat_c);

  // Rotate from geocentric to geodetic north/down (WMM report, eq. 17).
  const double tilt = lat_c - lat;
  GeomagneticField field;
  field.north_nt = north_c * std::cos(tilt) - down_c * std::sin(tilt);
  field.east_nt = east_c;
  field.down_nt = north_c * std::sin(tilt) + down_c * std::cos(tilt);
  field.horizontal_nt = std::hypot(field.north_nt, field.east_nt);
  field.total_nt = std::hypot(field.horizontal_nt, field.down_nt);
  field.inclination_deg = rad_to_deg(std::atan2(field.down_nt, field.horizontal_nt));
  field.declination_deg = rad_to_deg(std::atan2(field.east_nt, field.north_nt));
  field.decimal_year = decimal_year;
  field.date_in_validity = decimal_year >= model.epoch && decimal_year <= model.valid_until;
  if (!field.date_in_validity) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "date %.3f is outside %s's validity %.1f-%.1f: the field is extrapolated and "
                  "less accurate",
                  decimal_year, model.name.c_str(), model.epoch, model.valid_until);
    field.warning = text;
  }
  return field;
}

}  // namespace mwd
