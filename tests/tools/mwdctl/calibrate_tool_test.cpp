// `mwdctl calibrate-tool` run as a user runs it, on stand CSVs made from a
// synthetic tool with known truth: the file it writes gives the truth back,
// `apply` surveys raw readings with it, and bad input is refused naming the row.
#include "tools/mwdctl/calibrate_tool_command.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/sensor_model.hpp"
#include "daemon/base/calibration_file.hpp"
#include "tests/support/small_rotation.hpp"

namespace mwd::tools {
namespace {

constexpr double kT0 = 25.0;
const EarthField kField{48500.0, 62.0};

struct Truth {
  TriadCalibration acc, mag;
};

Truth truth() {
  Truth t;
  t.acc.order = t.mag.order = 1;
  t.acc.matrix[0] = small_rotation(0.3, -0.4, 0.2) * Eigen::Vector3d(1.007, 0.994, 1.003).asDiagonal() / 16000.0;
  t.acc.matrix[1] = t.acc.matrix[0] * -6e-5;
  t.acc.bias[0] = Eigen::Vector3d(64.0, -48.0, 30.0);
  t.acc.bias[1] = Eigen::Vector3d(0.2, -0.1, 0.15);
  t.mag.matrix[0] =
      small_rotation(-0.2, 0.45, -0.3) * Eigen::Vector3d(0.992, 1.008, 1.001).asDiagonal() * 2.0;  // 2 nT per count
  t.mag.matrix[1] = t.mag.matrix[0] * 5e-5;
  t.mag.bias[0] = Eigen::Vector3d(120.0, -90.0, 60.0);  // 240, 180, 120 nT
  t.mag.bias[1] = Eigen::Vector3d(0.2, 0.12, -0.15);
  return t;
}

Eigen::Vector3d reading(const TriadCalibration& t, const Eigen::Vector3d& v, double temp) {
  return t.matrix_at(temp - kT0).inverse() * v + t.bias_at(temp - kT0);
}

class CalibrateTool : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mwdctl-cal-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }

  // A stand run: per temperature, `per_temp` positions spread over the sphere.
  std::string stand_csv(const std::vector<double>& temps, int per_temp, double g_noise, double h_noise,
                        int saturated_position = 0) {
    const Truth t = truth();
    std::mt19937 rng(5);
    std::normal_distribution<double> unit(0.0, 1.0);
    std::ostringstream csv;
    csv << "position,inc_deg,azi_deg,tf_deg,temp_c,gx,gy,gz,hx,hy,hz\n";
    int n = 0;
    for (const double temp : temps) {
      for (int i = 0; i < per_temp; ++i) {
        const Attitude a{5.0 + 170.0 * (i % 6) / 5.0, std::fmod(i * 47.0 + 11.0, 360.0),
                         std::fmod(i * 83.0 + 7.0, 360.0)};
        const SensorReadings v = ideal_readings(a, kField);
        const Eigen::Vector3d g =
            reading(t.acc, v.g + g_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), temp);
        const Eigen::Vector3d h =
            reading(t.mag, v.h + h_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)), temp);
        const double gx = n + 1 == saturated_position ? 32767.0 : g.x();
        char line[400];
        std::snprintf(line, sizeof line, "%d,%.3f,%.3f,%.3f,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", ++n,
                      a.inclination_deg, a.azimuth_deg, a.toolface_deg, temp, gx, g.y(), g.z(), h.x(), h.y(), h.z());
        csv << line;
      }
    }
    return csv.str();
  }

  int run(std::vector<std::string> args) {
    out_.str("");
    err_.str("");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    return calibrate_tool_main(static_cast<int>(argv.size()), argv.data(), out_, err_);
  }

  std::string dir_;
  std::ostringstream out_, err_;
};

TEST_F(CalibrateTool, AStandRunGivesAFileThatHoldsTheTruth) {
  const std::string stand = write("stand.csv", stand_csv({25.0, 87.5, 150.0}, 24, 0.0005, 20.0));
  const std::string cal_path = dir_ + "/tool.cal";
  ASSERT_EQ(
      run({stand, "--reference-field", "48500,62", "--serial", "MWD-9", "-o", cal_path, "--valid-until", "2027-06-30"}),
      0)
      << err_.str() << out_.str();
  EXPECT_NE(out_.str().find("72 positions at 3 temperatures (25.0, 87.5, 150.0 degC), order 1"), std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("accelerometer.b0.x,"), std::string::npos);
  const ToolCalibration cal = daemon::read_calibration_file(cal_path);
  EXPECT_EQ(cal.serial, "MWD-9");
  EXPECT_EQ(cal.valid_until, "2027-06-30");
  EXPECT_EQ(cal.temp_min_c, 23.0);
  EXPECT_EQ(cal.temp_max_c, 152.0);
  EXPECT_EQ(cal.accelerometer.order, 1);
  // The truth, at the file's reference temperature, within a few of the fit's sigmas.
  const Truth t = truth();
  const double dt = cal.reference_temp_c - kT0;
  const Eigen::Vector3d bias_err_g = t.acc.matrix_at(dt) * (cal.accelerometer.bias_at(0.0) - t.acc.bias_at(dt));
  EXPECT_LT(bias_err_g.norm(), 0.0005) << "accelerometer bias, g";
  const Eigen::Vector3d bias_err_nt = t.mag.matrix_at(dt) * (cal.magnetometer.bias_at(0.0) - t.mag.bias_at(dt));
  EXPECT_LT(bias_err_nt.norm(), 30.0) << "magnetometer bias, nT";
  EXPECT_LT((cal.accelerometer.matrix_at(0.0) - t.acc.matrix_at(dt)).norm() / t.acc.matrix[0].norm(), 0.001);
  EXPECT_NEAR(cal.residual_field_nt, 20.0, 8.0) << "the field residual is that of the noise";
}

// A stand near the end of what a file holds: the range is clamped to it, so
// mwdd reads the file it writes.
TEST_F(CalibrateTool, TheRangeStaysWithinWhatAFileHolds) {
  const std::string stand = write("hot.csv", stand_csv({25.0, 249.0}, 12, 0.0, 0.0));
  const std::string cal_path = dir_ + "/hot.cal";
  ASSERT_EQ(run({stand, "--reference-field", "48500,62", "--serial", "MWD-9", "-o", cal_path}), 0) << err_.str();
  const ToolCalibration cal = daemon::read_calibration_file(cal_path);
  EXPECT_EQ(cal.temp_min_c, 23.0);
  EXPECT_EQ(cal.temp_max_c, 250.0);
}

TEST_F(CalibrateTool, ApplySurveysRawReadingsAsTheTruthAndFlagsATemperatureOutOfRange) {
  const std::string stand = write("stand.csv", stand_csv({25.0, 87.5, 150.0}, 24, 0.0, 0.0));
  const std::string cal_path = dir_ + "/tool.cal";
  ASSERT_EQ(run({stand, "--reference-field", "48500,62", "--serial", "MWD-9", "-o", cal_path}), 0) << err_.str();
  const Truth t = truth();
  const Attitude a{47.0, 123.0, 210.0};
  const SensorReadings v = ideal_readings(a, kField);
  std::ostringstream raw;
  raw << "temp_c,gx,gy,gz,hx,hy,hz\n";
  for (const double temp : {60.0, 170.0}) {
    const Eigen::Vector3d g = reading(t.acc, v.g, temp), h = reading(t.mag, v.h, temp);
    raw << temp << ',' << g.x() << ',' << g.y() << ',' << g.z() << ',' << h.x() << ',' << h.y() << ',' << h.z() << '\n';
  }
  ASSERT_EQ(run({"apply", cal_path, write("raw.csv", raw.str())}), 0) << err_.str();
  std::istringstream lines(out_.str());
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line))
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << out_.str();
  EXPECT_EQ(rows[0], "gx,gy,gz,hx,hy,hz,inclination_deg,azimuth_deg,toolface_deg,flags");
  double gx, gy, gz, hx, hy, hz, inc, azi, tf;
  char flags[64];
  ASSERT_EQ(std::sscanf(rows[1].c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%63s", &gx, &gy, &gz, &hx, &hy, &hz, &inc,
                        &azi, &tf, flags),
            10);
  EXPECT_NEAR(inc, a.inclination_deg, 0.002);
  EXPECT_NEAR(angle_diff(azi, a.azimuth_deg), 0.0, 0.005);
  EXPECT_NEAR(angle_diff(tf, a.toolface_deg), 0.0, 0.005);
  EXPECT_NEAR(gx, v.g.x(), 1e-5);
  EXPECT_NEAR(hz, v.h.z(), 1.0);
  EXPECT_STREQ(flags, "ok");
  EXPECT_NE(rows[2].find(",temperature_out_of_range"), std::string::npos) << rows[2];
  EXPECT_NE(err_.str().find("1 rows outside the calibration's temperature range"), std::string::npos) << err_.str();
}

// A tumble: the attitude columns are not needed and not read. The file keeps
// every magnitude and the dip (what a tumble can give); says in made_by what
// it cannot give.
TEST_F(CalibrateTool, ATumbleGivesMagnitudeAndDipWithoutKnownAttitudes) {
  std::string csv = stand_csv({25.0, 87.5, 150.0}, 24, 0.0, 0.0);
  // Drop inc_deg, azi_deg and tf_deg: a tumble knows no attitude.
  std::istringstream in(csv);
  std::ostringstream cut;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    cut << f[0];
    for (std::size_t i = 4; i < f.size(); ++i) cut << ',' << f[i];
    cut << '\n';
  }
  const std::string tumble = write("tumble.csv", cut.str());
  const std::string cal_path = dir_ + "/tumble.cal";
  EXPECT_EQ(run({tumble, "--reference-field", "48500,62", "--serial", "MWD-9", "-o", cal_path}), 3)
      << "without --tumble the attitudes are required";
  EXPECT_NE(err_.str().find("no column 'inc_deg'"), std::string::npos) << err_.str();
  ASSERT_EQ(run({tumble, "--tumble", "--reference-field", "48500,62", "--serial", "MWD-9", "-o", cal_path}), 0)
      << err_.str() << out_.str();
  EXPECT_NE(out_.str().find("# a tumble: magnitude and dip only"), std::string::npos) << out_.str();
  const ToolCalibration cal = daemon::read_calibration_file(cal_path);
  EXPECT_NE(cal.made_by.find("--tumble"), std::string::npos);
  EXPECT_NE(cal.made_by.find("no tilt of the block in the housing"), std::string::npos) << cal.made_by;
  const Truth t = truth();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_g = 0, worst_b = 0, worst_dip = 0;
  for (int i = 0; i < 40; ++i) {
    const Attitude a{rad_to_deg(std::acos(1.0 - 2.0 * u(rng))), 360.0 * u(rng), 360.0 * u(rng)};
    const double temp = 25.0 + 125.0 * u(rng);
    const SensorReadings v = ideal_readings(a, kField);
    const Eigen::Vector3d g = cal.gravity(reading(t.acc, v.g, temp), temp);
    const Eigen::Vector3d h = cal.field(reading(t.mag, v.h, temp), temp);
    worst_g = std::max(worst_g, std::abs(g.norm() - 1.0));
    worst_b = std::max(worst_b, std::abs(h.norm() - kField.total));
    worst_dip = std::max(worst_dip, std::abs(rad_to_deg(std::asin(g.dot(h) / (g.norm() * h.norm()))) - 62.0));
  }
  EXPECT_LT(worst_g, 1e-6);
  EXPECT_LT(worst_b, 0.05);
  EXPECT_LT(worst_dip, 1e-4);
}

TEST_F(CalibrateTool, BadInputIsRefusedNamingTheRow) {
  const std::string good = stand_csv({25.0, 87.5}, 12, 0.0, 0.0);
  const std::string cal = dir_ + "/tool.cal";
  const std::vector<std::string> common = {"--reference-field", "48500,62", "--serial", "S", "-o", cal};
  auto with = [&](std::string file) {
    std::vector<std::string> a = {std::move(file)};
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  // A missing column.
  std::string no_hz = good;
  no_hz.replace(no_hz.find(",hz\n"), 4, ",hq\n");
  EXPECT_EQ(run(with(write("a.csv", no_hz))), 3);
  EXPECT_NE(err_.str().find("no column 'hz'"), std::string::npos) << err_.str();
  // Too few positions at one temperature.
  std::string few = good;
  for (int i = 0; i < 3; ++i) few.erase(few.rfind('\n', few.size() - 2) + 1);
  EXPECT_EQ(run(with(write("b.csv", few))), 4);
  EXPECT_NE(err_.str().find("only 9 positions at 87.5 degC (lines 14, "), std::string::npos) << err_.str();
  // A saturated reading: position 5, on line 6.
  EXPECT_EQ(run(with(write("c.csv", stand_csv({25.0, 87.5}, 12, 0.0, 0.0, 5)))), 4) << err_.str();
  EXPECT_NE(err_.str().find("c.csv:6: gx = 32767 is at the sensor's saturation"), std::string::npos) << err_.str();
  // A temperature a calibration file cannot hold, on line 3.
  std::string hot = good;
  const auto row2 = hot.find('\n', hot.find('\n') + 1) + 1;  // the second data row
  std::string line2 = hot.substr(row2, hot.find('\n', row2) - row2);
  std::vector<std::string> f;
  std::stringstream fields(line2);
  for (std::string c; std::getline(fields, c, ',');) f.push_back(c);
  f[4] = "275.0";  // temp_c
  std::string edited;
  for (std::size_t i = 0; i < f.size(); ++i) edited += (i ? "," : "") + f[i];
  hot.replace(row2, line2.size(), edited);
  EXPECT_EQ(run(with(write("h.csv", hot))), 4) << err_.str();
  EXPECT_NE(err_.str().find("h.csv:3: temp_c = 275 degC is outside what a calibration file can hold"),
            std::string::npos)
      << err_.str();
  // A serial that cannot be part of an id.
  std::vector<std::string> spaced = with(write("s.csv", good));
  spaced[std::find(spaced.begin(), spaced.end(), "--serial") - spaced.begin() + 1] = "MWD 4471";
  EXPECT_EQ(run(spaced), 2);
  EXPECT_NE(err_.str().find("--serial may hold only printable ASCII without spaces"), std::string::npos) << err_.str();
  // An order the temperatures cannot give.
  std::vector<std::string> order = with(write("d.csv", good));
  order.insert(order.end(), {"--order", "2"});
  EXPECT_EQ(run(order), 4);
  EXPECT_NE(err_.str().find("--order 2 needs 3 distinct temperatures; the run has 2"), std::string::npos);
  // Local gravity from the latitude and height, or given, not both.
  std::vector<std::string> both = with(write("f.csv", good));
  both.insert(both.end(), {"--gravity", "1.001", "--latitude", "57"});
  EXPECT_EQ(run(both), 2);
  EXPECT_NE(err_.str().find("give --gravity or --latitude"), std::string::npos) << err_.str();
  std::vector<std::string> at = with(write("g.csv", good));
  at.insert(at.end(), {"--latitude", "57", "--height", "100"});
  EXPECT_EQ(run(at), 0) << err_.str();
  EXPECT_NE(out_.str().find("gravity 1.001 g"), std::string::npos) << out_.str().substr(0, 300);
  std::filesystem::remove(cal);
  // Usage.
  EXPECT_EQ(run({write("e.csv", good), "--serial", "S", "-o", cal}), 2);
  EXPECT_NE(err_.str().find("--reference-field TOTAL_NT,DIP_DEG is required"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(cal)) << "no file is written for a refused run";
}

TEST_F(CalibrateTool, RepeatsAreAveragedWithANote) {
  std::string csv = stand_csv({25.0}, 12, 0.0, 0.0);
  const std::size_t second = csv.find('\n') + 1;
  const std::size_t end = csv.find('\n', second) + 1;
  csv += csv.substr(second, end - second);  // the first position again
  ASSERT_EQ(run({write("s.csv", csv), "--reference-field", "48500,62", "--serial", "S", "-o", dir_ + "/t.cal"}), 0)
      << err_.str();
  EXPECT_NE(out_.str().find("# note: lines 2, 14 are the same attitude at the same temperature: averaged"),
            std::string::npos)
      << out_.str();
  EXPECT_NE(out_.str().find("12 positions at 1 temperature ("), std::string::npos);
}

// A vendor's forward form raw = A(T)·v + c(T) in the ISCWSA axes: imported,
// the calibration gives the tool-frame vectors of readings made by that form.
TEST_F(CalibrateTool, AVendorsForwardFormInTheIscwsaAxesImportsToTheSameVectors) {
  // The forward form of a tool, first against tool-frame vectors.
  Eigen::Matrix3d a0 = small_rotation(0.2, 0.3, -0.1) * Eigen::Vector3d(16100.0, 15900.0, 16050.0).asDiagonal();
  const Eigen::Matrix3d a1 = a0 * 7e-5;
  const Eigen::Vector3d c0(40.0, -30.0, 25.0), c1(0.3, -0.2, 0.1);
  // ISCWSA vectors: v_tool = M v_iscwsa, so A_iscwsa = A_tool · M.
  Eigen::Matrix3d m;
  m << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d i0 = a0 * m, i1 = a1 * m;
  auto row = [](const Eigen::Matrix3d& x, int r) {
    char b[200];
    std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", x(r, 0), x(r, 1), x(r, 2));
    return std::string(b);
  };
  auto vec = [](const Eigen::Vector3d& x) {
    char b[200];
    std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", x(0), x(1), x(2));
    return std::string(b);
  };
  std::string v =
      "[tool]\nserial = \"V-77\"\naxes = \"iscwsa\"\nreference_c = 25.0\nmin_c = 20.0\nmax_c = 150.0\n"
      "valid_until = \"2027-03-01\"\nmade = \"2026-11-02T08:00:00Z\"\nsource = \"vendor sheet 77\"\n";
  for (const char* t : {"accelerometer", "magnetometer"}) {
    v += std::string("[") + t + "]\norder = 1\nc0 = " + vec(c0) + "\nc1 = " + vec(c1) + "\n";
    for (int r = 0; r < 3; ++r) v += std::string("a0_") + "xyz"[r] + " = " + row(i0, r) + "\n";
    for (int r = 0; r < 3; ++r) v += std::string("a1_") + "xyz"[r] + " = " + row(i1, r) + "\n";
  }
  const std::string cal_path = dir_ + "/v.cal";
  ASSERT_EQ(run({"import", write("vendor.toml", v), "-o", cal_path, "--order", "2"}), 0) << err_.str();
  EXPECT_NE(out_.str().find("largest |K*A - I|"), std::string::npos) << out_.str();
  const ToolCalibration cal = daemon::read_calibration_file(cal_path);
  EXPECT_EQ(cal.serial, "V-77");
  EXPECT_NE(cal.made_by.find("vendor sheet 77"), std::string::npos);
  for (const double temp : {20.0, 70.0, 150.0}) {
    const double dt = temp - 25.0;
    const Eigen::Vector3d truth(0.31, -0.52, 0.79);
    const Eigen::Vector3d raw = (a0 + a1 * dt) * truth + c0 + c1 * dt;
    EXPECT_LT((cal.gravity(raw, temp) - truth).norm(), 1e-6) << temp;
  }
  // A vendor file with a key missing is refused naming it.
  std::string broken = v;
  broken.erase(broken.find("c1 = "), broken.find('\n', broken.find("c1 = ")) - broken.find("c1 = ") + 1);
  EXPECT_EQ(run({"import", write("broken.toml", broken), "-o", dir_ + "/b.cal"}), 3);
  EXPECT_NE(err_.str().find("accelerometer.c1: missing"), std::string::npos) << err_.str();
}

}  // namespace
}  // namespace mwd::tools
