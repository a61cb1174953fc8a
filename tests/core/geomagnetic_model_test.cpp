// WMM2025 evaluated by core/geomagnetic_model against NOAA's 12 published
// test values, plus the parser's refusals and the validity warning.
#include "core/geomagnetic_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "geo/wmm2025_embedded.hpp"

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct TestValue {
  double year, height_km, lat_deg, lon_deg, x, y, z, h, f, incl, decl;
};

std::vector<TestValue> read_test_values() {
  std::istringstream csv(read_text(MWD_DATA_DIR "/wmm/wmm2025_test_values.csv"));
  std::vector<TestValue> rows;
  std::string line;
  bool header_seen = false;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      EXPECT_EQ(line, "year,height_km,lat_deg,lon_deg,x_nt,y_nt,z_nt,h_nt,f_nt,incl_deg,decl_deg");
      header_seen = true;
      continue;
    }
    std::istringstream fields(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(fields, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 11u) << line;
    if (v.size() != 11) continue;
    rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]});
  }
  return rows;
}

mwd::GeomagneticModel wmm2025_from_file() {
  return mwd::parse_wmm_coefficients(read_text(MWD_DATA_DIR "/wmm/WMM2025.COF"));
}

TEST(GeomagneticModel, ParsesTheWmm2025Header) {
  const auto model = wmm2025_from_file();
  EXPECT_EQ(model.name, "WMM-2025");
  EXPECT_EQ(model.release_date, "11/13/2024");
  EXPECT_DOUBLE_EQ(model.epoch, 2025.0);
  EXPECT_DOUBLE_EQ(model.valid_until, 2030.0);
  EXPECT_EQ(model.max_degree, 12);
  EXPECT_DOUBLE_EQ(model.g[1][0], -29351.8);
  EXPECT_DOUBLE_EQ(model.h[1][1], 4545.4);
  EXPECT_DOUBLE_EQ(model.g_dot[1][1], 9.7);
  EXPECT_DOUBLE_EQ(model.h_dot[12][12], -0.1);
}

TEST(GeomagneticModel, EmbeddedCopyIsTheDataFile) {
  EXPECT_EQ(mwd::geo::wmm2025_cof_text(), read_text(MWD_DATA_DIR "/wmm/WMM2025.COF"));
}

// Every row and every column of NOAA's table, within 0.1 nT and 0.01 deg.
// The published values are rounded to those digits, so this is the test's
// resolution; the largest errors are printed for the record.
TEST(GeomagneticModel, ReproducesAllTwelvePublishedTestValues) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  const auto rows = read_test_values();
  ASSERT_EQ(rows.size(), 12u);
  double worst_nt = 0.0, worst_deg = 0.0;
  for (const TestValue& t : rows) {
    const auto f = mwd::evaluate_geomagnetic_field(model, {t.lat_deg, t.lon_deg, t.height_km}, t.year);
    SCOPED_TRACE(testing::Message() << "year " << t.year << " height " << t.height_km << " km lat " << t.lat_deg
                                    << " lon " << t.lon_deg);
    const std::pair<double, double> field_pairs[] = {
        {f.north_nt, t.x}, {f.east_nt, t.y}, {f.down_nt, t.z}, {f.horizontal_nt, t.h}, {f.total_nt, t.f}};
    const char* field_names[] = {"x", "y", "z", "h", "f"};
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(field_pairs[i].first, field_pairs[i].second, 0.1) << field_names[i];
      worst_nt = std::max(worst_nt, std::abs(field_pairs[i].first - field_pairs[i].second));
    }
    EXPECT_NEAR(f.inclination_deg, t.incl, 0.01) << "incl";
    EXPECT_NEAR(f.declination_deg, t.decl, 0.01) << "decl";
    worst_deg = std::max({worst_deg, std::abs(f.inclination_deg - t.incl), std::abs(f.declination_deg - t.decl)});
    EXPECT_TRUE(f.date_in_validity);
    EXPECT_TRUE(f.warning.empty());
  }
  std::cout << "largest error against the published values: " << worst_nt << " nT, " << worst_deg << " deg\n";
}

TEST(GeomagneticModel, ComponentsAreConsistent) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  const auto f = mwd::evaluate_geomagnetic_field(model, {57.1, -2.1, 0.2}, 2026.5);
  EXPECT_NEAR(f.horizontal_nt, std::hypot(f.north_nt, f.east_nt), 1e-9);
  EXPECT_NEAR(f.total_nt, std::hypot(f.horizontal_nt, f.down_nt), 1e-9);
  EXPECT_NEAR(std::tan(f.inclination_deg * std::numbers::pi / 180.0), f.down_nt / f.horizontal_nt, 1e-9);
  EXPECT_GT(f.inclination_deg, 60.0);  // Aberdeen: steep dip, small westerly declination
  EXPECT_LT(f.declination_deg, 0.0);
  EXPECT_GT(f.declination_deg, -5.0);
}

TEST(GeomagneticModel, SecularVariationIsLinearInTime) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  const mwd::GeodeticPosition site{30.0, 45.0, 1.0};
  const auto a = mwd::evaluate_geomagnetic_field(model, site, 2025.0);
  const auto b = mwd::evaluate_geomagnetic_field(model, site, 2026.0);
  const auto c = mwd::evaluate_geomagnetic_field(model, site, 2027.0);
  EXPECT_NE(a.north_nt, b.north_nt);
  EXPECT_NEAR(b.north_nt - a.north_nt, c.north_nt - b.north_nt, 1e-6);
  EXPECT_NEAR(b.down_nt - a.down_nt, c.down_nt - b.down_nt, 1e-6);
}

TEST(GeomagneticModel, DateOutsideTheModelLifeWarnsButEvaluates) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  for (double year : {2024.5, 2030.5}) {
    const auto f = mwd::evaluate_geomagnetic_field(model, {10.0, 20.0, 0.0}, year);
    EXPECT_FALSE(f.date_in_validity) << year;
    EXPECT_NE(f.warning.find("outside WMM-2025's validity 2025.0-2030.0"), std::string::npos) << f.warning;
    EXPECT_GT(f.total_nt, 20000.0);
  }
  EXPECT_TRUE(mwd::evaluate_geomagnetic_field(model, {10.0, 20.0, 0.0}, 2030.0).date_in_validity);
}

TEST(GeomagneticModel, PoleIsFinite) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  for (double lat : {90.0, -90.0}) {
    const auto f = mwd::evaluate_geomagnetic_field(model, {lat, 0.0, 0.0}, 2026.0);
    EXPECT_TRUE(std::isfinite(f.north_nt) && std::isfinite(f.east_nt) && std::isfinite(f.down_nt)) << lat;
    EXPECT_GT(std::abs(f.inclination_deg), 60.0) << lat;
    // Continuous with a point 11 m away.
    const auto near = mwd::evaluate_geomagnetic_field(model, {lat * 0.999999, 0.0, 0.0}, 2026.0);
    EXPECT_NEAR(f.total_nt, near.total_nt, 0.5) << lat;
    EXPECT_NEAR(f.inclination_deg, near.inclination_deg, 1e-3) << lat;
  }
}

TEST(GeomagneticModel, RefusesBadPositions) {
  const auto model = mwd::parse_wmm_coefficients(mwd::geo::wmm2025_cof_text());
  EXPECT_THROW(mwd::evaluate_geomagnetic_field(model, {90.5, 0.0, 0.0}, 2026.0), mwd::GeomagneticModelError);
  EXPECT_THROW(mwd::evaluate_geomagnetic_field(model, {NAN, 0.0, 0.0}, 2026.0), mwd::GeomagneticModelError);
  EXPECT_THROW(mwd::evaluate_geomagnetic_field(model, {0.0, 0.0, 0.0}, INFINITY), mwd::GeomagneticModelError);
  EXPECT_THROW(mwd::evaluate_geomagnetic_field(mwd::GeomagneticModel{}, {0.0, 0.0, 0.0}, 2026.0),
               mwd::GeomagneticModelError);
}

void expect_refused(const std::string& text, const std::string& reason_part) {
  try {
    mwd::parse_wmm_coefficients(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const mwd::GeomagneticModelError& e) {
    EXPECT_NE(std::string(e.what()).find(reason_part), std::string::npos) << e.what();
  }
}

TEST(GeomagneticModel, ParserRefusesDamagedFiles) {
  expect_refused("", "empty");
  expect_refused("2025.0 WMM-2025 x\n999999\n", "no coefficients");
  expect_refused("2025.0 WMM-2025 x\n 1 0 1 0 0 0\n", "lacks n=1 m=1");
  expect_refused("2025.0 WMM-2025 x\n 1 0 1 0 0 0\n 1 0 1 0 0 0\n", "line 3: n=1 m=0 given twice");
  expect_refused("2025.0 WMM-2025 x\n 1 2 1 0 0 0\n", "line 2: degree 1 order 2");
  expect_refused("2025.0 WMM-2025 x\n 13 0 1 0 0 0\n", "outside 1 <= n <= 12");
  expect_refused("2025.0 WMM-2025 x\n 1 0 1.5x 0 0 0\n", "line 2: '1.5x' is not a number");
  expect_refused("2025.0 WMM-2025 x\n 1 0 1 0 0\n", "expected 'n m g h gdot hdot'");
  expect_refused("WMM 2025\n", "'WMM' is not a number");
  // A degree-1 model is complete with (1,0) and (1,1); CRLF line ends are fine.
  const auto dipole = mwd::parse_wmm_coefficients("2020.0 DIPOLE\r\n 1 0 -30000 0 0 0\r\n 1 1 0 0 0 0\r\n");
  EXPECT_EQ(dipole.max_degree, 1);
  // An axial dipole: at the geographic equator the field points north, no east or down part to speak of.
  const auto f = mwd::evaluate_geomagnetic_field(dipole, {0.0, 0.0, 0.0}, 2020.0);
  EXPECT_GT(f.north_nt, 29000.0);
  EXPECT_NEAR(f.east_nt, 0.0, 1e-9);
  EXPECT_NEAR(f.declination_deg, 0.0, 1e-9);
}

}  // namespace
