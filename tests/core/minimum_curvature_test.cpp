#include "core/minimum_curvature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/angles.hpp"

namespace mwd {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFootInMetres = 0.3048;

std::vector<std::optional<WellpathPoint>> wellpath(const TieIn& tie, double vs_azimuth_deg, double course,
                                                   const std::vector<WellpathStation>& stations) {
  std::vector<std::optional<WellpathPoint>> out(stations.size());
  compute_wellpath(tie, vs_azimuth_deg, course, stations, out);
  return out;
}

WellpathPoint start_at(const TieIn& t) { return {t.md, t.tvd, t.north, t.east, 0.0, 0.0, 0.0}; }

// Published example (Lapeyrouse, "Formulas and Calculations for Drilling,
// Production and Workover", as reproduced on drillingformulas.com, "Minimum
// Curvature Method"): 3500 ft, 15 deg, 20 deg to 3600 ft, 25 deg, 45 deg;
// published: dogleg 0.22605 rad = 12.95 deg, RF 1.00408, North 27.22 ft,
// East 19.45 ft, TVD 94.01 ft.
// Worked by hand:
//   cos DL = cos(25-15) - sin15 sin25 (1 - cos(45-20))
//          = 0.984808 - 0.258819 * 0.422618 * 0.093692 = 0.974560
//   DL = 12.9517 deg = 0.226049 rad
//   RF = 2/DL tan(DL/2) = 8.847641 * 0.113508 = 1.004280
//   dMD/2 RF = 50.2140
//   dN   = 50.2140 (sin15 cos20 + sin25 cos45) = 50.2140 (0.243210 + 0.298836) = 27.218
//   dE   = 50.2140 (sin15 sin20 + sin25 sin45) = 50.2140 (0.088521 + 0.298836) = 19.451
//   dTVD = 50.2140 (cos15 + cos25)             = 50.2140 (0.965926 + 0.906308) = 94.012
// North, East, TVD and the dogleg agree with the published figures. The
// published RF (1.00408) does not: with it TVD would be 93.99, not 94.01;
// its digits look transposed from 1.00428, which the formula gives.
TEST(MinimumCurvature, PublishedTextbookExample) {
  const TieIn tie{3500.0, 0.0, 0.0, 0.0, 15.0, 20.0};
  const WellpathPoint p = minimum_curvature_step(start_at(tie), {3500.0, 15.0, 20.0}, {3600.0, 25.0, 45.0}, 0.0, 100.0);
  EXPECT_NEAR(p.dogleg_deg, 12.95, 0.005);
  EXPECT_NEAR(deg_to_rad(p.dogleg_deg), 0.22605, 0.000005);
  EXPECT_NEAR(p.north, 27.22, 0.005);
  EXPECT_NEAR(p.east, 19.45, 0.005);
  EXPECT_NEAR(p.tvd, 94.01, 0.005);
  EXPECT_NEAR(p.dls_deg_per_course, 12.95, 0.005);  // a 100 ft course: DLS equals the dogleg
  // RF recovered from TVD over the balanced-tangential TVD (our working, see above).
  const double balanced_tvd = 50.0 * (std::cos(deg_to_rad(15.0)) + std::cos(deg_to_rad(25.0)));
  EXPECT_NEAR(p.tvd / balanced_tvd, 1.00428, 0.000005);
}

// The two-station example 3500 ft, 15 deg, 20 deg to 3600 ft, 19 deg, 25 deg,
// worked by hand (figures to the digits shown):
//   cos DL = cos4 - sin15 sin19 (1 - cos5)
//          = 0.9975641 - 0.2588190 * 0.3255682 * 0.0038053 = 0.9975641 - 0.0003206 = 0.9972434
//   DL = 4.2552 deg = 0.0742680 rad
//   RF = 1 + DL^2/12 + ... = 1 + 0.0004596 = 1.0004599
//   dMD/2 RF = 50.02299
//   dTVD = 50.02299 (cos15 + cos19)             = 50.02299 (0.9659258 + 0.9455186) = 95.6162
//   dN   = 50.02299 (sin15 cos20 + sin19 cos25) = 50.02299 (0.2432103 + 0.2950650) = 26.9261
//   dE   = 50.02299 (sin15 sin20 + sin19 sin25) = 50.02299 (0.0885213 + 0.1375910) = 11.3108
// (These are our own figures; the brief that asked for this example quoted
// dTVD 97.0, dN 23.0, dE 9.3, which the formulas do not give.)
TEST(MinimumCurvature, TwoStationExampleWorkedByHand) {
  const TieIn tie{3500.0, 0.0, 0.0, 0.0, 15.0, 20.0};
  const auto out = wellpath(tie, 0.0, 100.0, {{3600.0, 19.0, 25.0}});
  ASSERT_TRUE(out[0]);
  EXPECT_NEAR(out[0]->dogleg_deg, 4.2552, 0.00005);
  EXPECT_NEAR(out[0]->tvd, 95.6162, 0.00005);
  EXPECT_NEAR(out[0]->north, 26.9261, 0.00005);
  EXPECT_NEAR(out[0]->east, 11.3108, 0.00005);
  EXPECT_NEAR(out[0]->md, 3600.0, 0.0);
  const double balanced_tvd = 50.0 * (std::cos(deg_to_rad(15.0)) + std::cos(deg_to_rad(19.0)));
  EXPECT_NEAR(out[0]->tvd / balanced_tvd, 1.0004599, 0.0000001);
}

TEST(MinimumCurvature, StraightVerticalHoleHasTvdEqualToMd) {
  const TieIn tie{};  // surface, vertical
  std::vector<WellpathStation> stations;
  for (int i = 1; i <= 20; ++i) stations.push_back({50.0 * i, 0.0, kNaN});  // azimuth undefined
  const auto out = wellpath(tie, 30.0, 30.0, stations);
  for (std::size_t i = 0; i < stations.size(); ++i) {
    ASSERT_TRUE(out[i]) << i;
    EXPECT_DOUBLE_EQ(out[i]->tvd, stations[i].md);
    EXPECT_EQ(out[i]->north, 0.0);
    EXPECT_EQ(out[i]->east, 0.0);
    EXPECT_EQ(out[i]->vertical_section, 0.0);
    EXPECT_EQ(out[i]->dogleg_deg, 0.0);
    EXPECT_EQ(out[i]->dls_deg_per_course, 0.0);
  }
}

// A build of 3 deg/30 m from vertical, toward azimuth 60: a circle of radius
// R = 30 / (3 deg in rad) in the vertical plane of azimuth 60, on which
// minimum curvature is exact: after an arc s, inclination s/R, TVD R sin(s/R),
// horizontal displacement R (1 - cos(s/R)).
TEST(MinimumCurvature, ConstantBuildFollowsTheCircle) {
  const double build_deg_per_30 = 3.0;
  const double r = 30.0 / deg_to_rad(build_deg_per_30);
  const double kick_off = 400.0;
  const TieIn tie{kick_off, kick_off, 0.0, 0.0, 0.0, 60.0};
  std::vector<WellpathStation> stations;
  for (int i = 1; i <= 45; ++i) {  // every 20 m, to 90 deg at 1300 m
    const double s = 20.0 * i;
    stations.push_back({kick_off + s, rad_to_deg(s / r), 60.0});
  }
  const auto out = wellpath(tie, 60.0, 30.0, stations);
  for (std::size_t i = 0; i < stations.size(); ++i) {
    ASSERT_TRUE(out[i]) << i;
    const double theta = (stations[i].md - kick_off) / r;
    const double h = r * (1.0 - std::cos(theta));
    EXPECT_NEAR(out[i]->tvd, kick_off + r * std::sin(theta), 1e-9) << i;
    EXPECT_NEAR(out[i]->north, h * std::cos(deg_to_rad(60.0)), 1e-9) << i;
    EXPECT_NEAR(out[i]->east, h * std::sin(deg_to_rad(60.0)), 1e-9) << i;
    EXPECT_NEAR(out[i]->vertical_section, h, 1e-9) << i;
    EXPECT_NEAR(out[i]->dogleg_deg, 2.0, 1e-9) << i;  // 20 m at 3 deg/30 m
    EXPECT_NEAR(out[i]->dls_deg_per_course, build_deg_per_30, 1e-9) << i;
  }
  EXPECT_NEAR(out.back()->tvd, kick_off + r, 1e-9);  // landed horizontal at the radius
}

// Horizontal (inclination 90) turning right at 10 deg/30 m from north: a
// circle of radius R = 30 / (10 deg in rad) in the horizontal plane; after an
// arc s, north R sin(s/R), east R (1 - cos(s/R)), TVD unchanged.
TEST(MinimumCurvature, HorizontalTurnFollowsTheCircle) {
  const double r = 30.0 / deg_to_rad(10.0);
  const TieIn tie{2000.0, 1500.0, 100.0, -50.0, 90.0, 0.0};
  std::vector<WellpathStation> stations;
  for (int i = 1; i <= 35; ++i) stations.push_back({2000.0 + 30.0 * i, 90.0, 10.0 * i});  // round to 350 deg
  const auto out = wellpath(tie, 0.0, 30.0, stations);
  for (std::size_t i = 0; i < stations.size(); ++i) {
    ASSERT_TRUE(out[i]) << i;
    const double a = (stations[i].md - 2000.0) / r;
    EXPECT_NEAR(out[i]->tvd, 1500.0, 1e-9) << i;
    EXPECT_NEAR(out[i]->north, 100.0 + r * std::sin(a), 1e-9) << i;
    EXPECT_NEAR(out[i]->east, -50.0 + r * (1.0 - std::cos(a)), 1e-9) << i;
    EXPECT_NEAR(out[i]->dls_deg_per_course, 10.0, 1e-9) << i;
  }
}

TEST(MinimumCurvature, StationsInAnyOrderGiveTheSamePath) {
  const TieIn tie{100.0, 100.0, 0.0, 0.0, 0.0, 0.0};
  const std::vector<WellpathStation> sorted{
      {130.0, 2.0, 40.0}, {160.0, 5.5, 47.0}, {190.0, 9.0, 52.0}, {220.0, 12.0, 50.0}, {250.0, 14.0, 44.0}};
  const std::vector<WellpathStation> shuffled{sorted[3], sorted[0], sorted[4], sorted[2], sorted[1]};
  const auto a = wellpath(tie, 45.0, 30.0, sorted);
  const auto b = wellpath(tie, 45.0, 30.0, shuffled);
  const int where[] = {3, 0, 4, 2, 1};
  for (int j = 0; j < 5; ++j) {
    ASSERT_TRUE(a[where[j]] && b[j]) << j;
    EXPECT_EQ(b[j]->md, a[where[j]]->md);
    EXPECT_EQ(b[j]->tvd, a[where[j]]->tvd);
    EXPECT_EQ(b[j]->north, a[where[j]]->north);
    EXPECT_EQ(b[j]->east, a[where[j]]->east);
    EXPECT_EQ(b[j]->dls_deg_per_course, a[where[j]]->dls_deg_per_course);
  }
  // And the chain is the chain of steps, each from the one before.
  WellpathPoint at = start_at(tie);
  WellpathStation at_station{tie.md, tie.inclination_deg, tie.azimuth_deg};
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    at = minimum_curvature_step(at, at_station, sorted[i], 45.0, 30.0);
    at_station = sorted[i];
    EXPECT_NEAR(a[i]->tvd, at.tvd, 1e-12);
    EXPECT_NEAR(a[i]->north, at.north, 1e-12);
    EXPECT_NEAR(a[i]->east, at.east, 1e-12);
  }
}

TEST(MinimumCurvature, OfStationsAtOneMdTheLastGivenIsUsed) {
  const TieIn tie{};
  const auto out =
      wellpath(tie, 0.0, 30.0,
               {{100.0, 10.0, 0.0}, {50.0, 0.0, 0.0}, {100.0, 20.0, 90.0}, {150.0, 20.0, 90.0}, {100.0, 30.0, 180.0}});
  EXPECT_FALSE(out[0]);
  EXPECT_FALSE(out[2]);
  ASSERT_TRUE(out[1] && out[3] && out[4]);
  // The kept one is the last given (inclination 30, azimuth 180): south, no east.
  const WellpathPoint expected = minimum_curvature_step(*out[1], {50.0, 0.0, 0.0}, {100.0, 30.0, 180.0}, 0.0, 30.0);
  EXPECT_EQ(out[4]->north, expected.north);
  EXPECT_LT(out[4]->north, 0.0);
  EXPECT_NEAR(out[4]->east, 0.0, 1e-12);
  // And the next station chains on from it.
  const WellpathPoint next = minimum_curvature_step(expected, {100.0, 30.0, 180.0}, {150.0, 20.0, 90.0}, 0.0, 30.0);
  EXPECT_EQ(out[3]->tvd, next.tvd);
  EXPECT_EQ(out[3]->east, next.east);
}

TEST(MinimumCurvature, StationsOffThePath) {
  const TieIn tie{500.0, 480.0, 10.0, 5.0, 8.0, 120.0};
  const auto out = wellpath(tie, 0.0, 30.0,
                            {{kNaN, 10.0, 120.0},   // no depth
                             {600.0, kNaN, 120.0},  // no inclination
                             {500.0, 9.0, 120.0},   // at the tie-in
                             {450.0, 9.0, 120.0},   // above it
                             {650.0, 12.0, kNaN},   // azimuth undefined, but not vertical
                             {std::numeric_limits<double>::infinity(), 10.0, 120.0},
                             {700.0, 10.0, 121.0}});  // on the path
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(out[i]) << i;
  ASSERT_TRUE(out[6]);
  // Chained straight from the tie-in: the stations off the path are skipped.
  const WellpathPoint expected = minimum_curvature_step({500.0, 480.0, 10.0, 5.0, 0.0, 0.0, 0.0}, {500.0, 8.0, 120.0},
                                                        {700.0, 10.0, 121.0}, 0.0, 30.0);
  EXPECT_EQ(out[6]->tvd, expected.tvd);
  EXPECT_EQ(out[6]->north, expected.north);
  EXPECT_NEAR(out[6]->dls_deg_per_course, expected.dogleg_deg * 30.0 / 200.0, 1e-12);
}

TEST(MinimumCurvature, UndefinedAzimuthOfAVerticalStationIsTakenAsZero) {
  const TieIn tie{};
  const auto out = wellpath(tie, 0.0, 30.0, {{100.0, 5e-7, kNaN}, {200.0, 2e-6, kNaN}, {300.0, 3.0, 90.0}});
  ASSERT_TRUE(out[0]);
  EXPECT_FALSE(out[1]);  // 2e-6 deg is not below the 1e-6 deg limit
  ASSERT_TRUE(out[2]);
  const WellpathPoint expected = minimum_curvature_step(*out[0], {100.0, 5e-7, 0.0}, {300.0, 3.0, 90.0}, 0.0, 30.0);
  EXPECT_EQ(out[2]->east, expected.east);

  // The tie-in follows the same rule.
  EXPECT_TRUE(wellpath({0, 0, 0, 0, 0.0, kNaN}, 0.0, 30.0, {{100.0, 1.0, 10.0}})[0]);
  EXPECT_FALSE(wellpath({0, 0, 0, 0, 5.0, kNaN}, 0.0, 30.0, {{100.0, 1.0, 10.0}})[0]);
  EXPECT_FALSE(wellpath({0, kNaN, 0, 0, 0.0, 0.0}, 0.0, 30.0, {{100.0, 1.0, 10.0}})[0]);
}

// No 0/0 as the dogleg goes to zero: RF -> 1, and the dogleg itself stays
// accurate where acos(cos DL) would round to zero.
TEST(MinimumCurvature, SmallAndZeroDoglegs) {
  const WellpathPoint from{1000.0, 900.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const WellpathPoint same = minimum_curvature_step(from, {1000.0, 45.0, 30.0}, {1030.0, 45.0, 30.0}, 30.0, 30.0);
  EXPECT_EQ(same.dogleg_deg, 0.0);
  EXPECT_EQ(same.dls_deg_per_course, 0.0);
  const double s45 = std::sin(deg_to_rad(45.0));
  EXPECT_NEAR(same.tvd, 900.0 + 30.0 * std::cos(deg_to_rad(45.0)), 1e-12);
  EXPECT_NEAR(same.vertical_section, 30.0 * s45, 1e-12);

  for (double d_azi : {1e-9, 1e-6, 1e-3, 0.05, 0.06, 1.0}) {
    const WellpathPoint p = minimum_curvature_step(from, {1000.0, 90.0, 0.0}, {1030.0, 90.0, d_azi}, 0.0, 30.0);
    EXPECT_NEAR(p.dogleg_deg, d_azi, d_azi * 1e-9) << d_azi;
    // A horizontal arc of angle a and length L: chord 2 L / a sin(a/2).
    const double a = deg_to_rad(d_azi);
    const double chord = 2.0 * 30.0 / a * std::sin(a / 2.0);
    EXPECT_NEAR(std::hypot(p.north, p.east), chord, 1e-12) << d_azi;
    EXPECT_NEAR(p.tvd, 900.0, 1e-12);
    EXPECT_TRUE(std::isfinite(p.north) && std::isfinite(p.east)) << d_azi;
  }
}

// The same well in feet and in metres: positions scale by the foot, and DLS
// per 100 ft is DLS per 30 m times 100 ft / 30 m = 30.48 / 30.
TEST(MinimumCurvature, FeetAndMetresAgree) {
  const std::vector<WellpathStation> metres{
      {1030.0, 3.0, 200.0}, {1060.0, 7.5, 210.0}, {1090.0, 12.0, 215.0}, {1120.0, 15.0, 214.0}};
  std::vector<WellpathStation> feet;
  for (const WellpathStation& s : metres) feet.push_back({s.md / kFootInMetres, s.inclination_deg, s.azimuth_deg});
  const TieIn tie_m{1000.0, 995.0, 3.0, -2.0, 1.0, 190.0};
  const TieIn tie_ft{tie_m.md / kFootInMetres,
                     tie_m.tvd / kFootInMetres,
                     tie_m.north / kFootInMetres,
                     tie_m.east / kFootInMetres,
                     1.0,
                     190.0};
  const auto m = wellpath(tie_m, 210.0, 30.0, metres);
  const auto f = wellpath(tie_ft, 210.0, 100.0, feet);
  for (std::size_t i = 0; i < metres.size(); ++i) {
    ASSERT_TRUE(m[i] && f[i]);
    EXPECT_NEAR(f[i]->tvd * kFootInMetres, m[i]->tvd, 1e-9);
    EXPECT_NEAR(f[i]->north * kFootInMetres, m[i]->north, 1e-9);
    EXPECT_NEAR(f[i]->east * kFootInMetres, m[i]->east, 1e-9);
    EXPECT_NEAR(f[i]->vertical_section * kFootInMetres, m[i]->vertical_section, 1e-9);
    EXPECT_NEAR(f[i]->dogleg_deg, m[i]->dogleg_deg, 1e-12);
    EXPECT_NEAR(f[i]->dls_deg_per_course, m[i]->dls_deg_per_course * 30.48 / 30.0, 1e-9);
  }
  // 4.5 deg of build (with 10 deg of turn) over 30 m is more than 4.5 deg/30 m.
  EXPECT_GT(m[1]->dls_deg_per_course, 4.5);
}

// Vertical section: the horizontal position projected on the VS azimuth.
TEST(MinimumCurvature, VerticalSectionAlongItsAzimuth) {
  // A straight hole at 30 deg inclination toward azimuth 45, from a tie-in 10 m north, 20 m east.
  const TieIn tie{100.0, 100.0, 10.0, 20.0, 30.0, 45.0};
  const std::vector<WellpathStation> st{{300.0, 30.0, 45.0}};
  const double h = 200.0 * std::sin(deg_to_rad(30.0));  // 100 m of horizontal displacement
  const double n = 10.0 + h * std::cos(deg_to_rad(45.0)), e = 20.0 + h * std::sin(deg_to_rad(45.0));
  for (double vs_az : {0.0, 45.0, 90.0, 135.0, 225.0, 300.0}) {
    const auto out = wellpath(tie, vs_az, 30.0, st);
    ASSERT_TRUE(out[0]);
    const double a = deg_to_rad(vs_az);
    EXPECT_NEAR(out[0]->vertical_section, n * std::cos(a) + e * std::sin(a), 1e-9) << vs_az;
  }
  // Along the hole's own azimuth, from a tie-in at the origin: VS is the whole displacement.
  const auto along = wellpath({100.0, 100.0, 0.0, 0.0, 30.0, 45.0}, 45.0, 30.0, st);
  EXPECT_NEAR(along[0]->vertical_section, h, 1e-9);
  const auto across = wellpath({100.0, 100.0, 0.0, 0.0, 30.0, 45.0}, 135.0, 30.0, st);
  EXPECT_NEAR(across[0]->vertical_section, 0.0, 1e-9);
  const auto behind = wellpath({100.0, 100.0, 0.0, 0.0, 30.0, 45.0}, 225.0, 30.0, st);
  EXPECT_NEAR(behind[0]->vertical_section, -h, 1e-9);
  EXPECT_NEAR(along[0]->tvd, 100.0 + 200.0 * std::cos(deg_to_rad(30.0)), 1e-9);
}

TEST(MinimumCurvature, OutputLongerThanStationsIsCleared) {
  const std::vector<WellpathStation> st{{100.0, 1.0, 10.0}};
  std::vector<std::optional<WellpathPoint>> out(3, WellpathPoint{1, 1, 1, 1, 1, 1, 1});
  compute_wellpath({}, 0.0, 30.0, st, out);
  EXPECT_TRUE(out[0]);
  EXPECT_FALSE(out[1]);
  EXPECT_FALSE(out[2]);
  compute_wellpath({}, 0.0, 30.0, {}, out);
  EXPECT_FALSE(out[0]);
}

}  // namespace
}  // namespace mwd
