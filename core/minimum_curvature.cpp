#include "core/minimum_curvature.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/angles.hpp"

namespace mwd {

namespace {

// Below this inclination an undefined azimuth does not matter: the tangent
// is vertical to well within a double's precision of any position.
constexpr double kVerticalInclinationDeg = 1e-6;

Eigen::Vector3d tangent(const WellpathStation& s) {
  const double i = deg_to_rad(s.inclination_deg);
  const double a = deg_to_rad(s.azimuth_deg);
  return {std::sin(i) * std::cos(a), std::sin(i) * std::sin(a), std::cos(i)};  // north, east, down
}

// 2/x tan(x/2), the arc's length over the two tangents' half-sum. Its series
// 1 + x^2/12 + x^4/120 + ... is used for small x, where the closed form
// would divide 0 by 0 (and loses digits well before that).
double ratio_factor(double dogleg_rad) {
  if (dogleg_rad < 1e-3) {
    const double x2 = dogleg_rad * dogleg_rad;
    return 1.0 + x2 / 12.0 + x2 * x2 / 120.0;
  }
  return 2.0 / dogleg_rad * std::tan(dogleg_rad / 2.0);
}

double vertical_section(double north, double east, double vs_azimuth_deg) {
  const double a = deg_to_rad(vs_azimuth_deg);
  return north * std::cos(a) + east * std::sin(a);
}

// The station as it goes into the chain, or nullopt when it is not on the path.
std::optional<WellpathStation> usable(WellpathStation s) {
  if (!std::isfinite(s.md) || !std::isfinite(s.inclination_deg)) return std::nullopt;
  if (!std::isfinite(s.azimuth_deg)) {
    if (std::abs(s.inclination_deg) >= kVerticalInclinationDeg) return std::nullopt;
    s.azimuth_deg = 0.0;
  }
  return s;
}

}  // namespace

WellpathPoint minimum_curvature_step(const WellpathPoint& from, const WellpathStation& from_station,
                                     const WellpathStation& to, double vs_azimuth_deg, double course_length) {
  const Eigen::Vector3d t1 = tangent(from_station);
  const Eigen::Vector3d t2 = tangent(to);
  // The angle between the tangents from chord and sum: exact at small
  // doglegs, where acos of the usual cosine formula loses half the digits.
  const double dogleg = 2.0 * std::atan2((t2 - t1).norm(), (t2 + t1).norm());
  const double course = to.md - from.md;
  const Eigen::Vector3d d = course / 2.0 * ratio_factor(dogleg) * (t1 + t2);

  WellpathPoint p;
  p.md = to.md;
  p.north = from.north + d.x();
  p.east = from.east + d.y();
  p.tvd = from.tvd + d.z();
  p.vertical_section = vertical_section(p.north, p.east, vs_azimuth_deg);
  p.dogleg_deg = rad_to_deg(dogleg);
  p.dls_deg_per_course =
      course > 0.0 ? p.dogleg_deg * course_length / course : std::numeric_limits<double>::quiet_NaN();
  return p;
}

void compute_wellpath(const TieIn& tie_in, double vs_azimuth_deg, double course_length,
                      std::span<const WellpathStation> stations, std::span<std::optional<WellpathPoint>> out) {
  std::fill(out.begin(), out.end(), std::nullopt);
  const std::size_t n = std::min(stations.size(), out.size());

  const std::optional<WellpathStation> tie_station = usable({tie_in.md, tie_in.inclination_deg, tie_in.azimuth_deg});
  if (!tie_station || !std::isfinite(tie_in.tvd) || !std::isfinite(tie_in.north) || !std::isfinite(tie_in.east)) return;

  struct Entry {
    std::size_t index;
    WellpathStation station;
  };
  std::vector<Entry> chain;
  chain.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<WellpathStation> s = usable(stations[i]);
    if (s && s->md > tie_in.md) chain.push_back({i, *s});
  }
  // Stable, so stations of equal MD stay in the caller's order and the last
  // of each run is the one kept.
  std::stable_sort(chain.begin(), chain.end(),
                   [](const Entry& a, const Entry& b) { return a.station.md < b.station.md; });

  WellpathPoint at{
      tie_in.md, tie_in.tvd, tie_in.north, tie_in.east, vertical_section(tie_in.north, tie_in.east, vs_azimuth_deg),
      0.0,       0.0};
  WellpathStation at_station = *tie_station;
  for (std::size_t k = 0; k < chain.size(); ++k) {
    if (k + 1 < chain.size() && chain[k + 1].station.md == chain[k].station.md) continue;
    at = minimum_curvature_step(at, at_station, chain[k].station, vs_azimuth_deg, course_length);
    at_station = chain[k].station;
    out[chain[k].index] = at;
  }
}

}  // namespace mwd
