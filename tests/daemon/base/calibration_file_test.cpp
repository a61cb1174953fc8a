// The calibration file: what is written reads back to the same doubles; a
// truncated or hand-edited file is refused with its key and reason.
#include "daemon/base/calibration_file.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "daemon/base/config_reader.hpp"

namespace mwd::daemon {
namespace {

ToolCalibration sample() {
  ToolCalibration cal;
  cal.serial = "MWD-4471";
  cal.made_utc = "2026-12-17T10:00:00Z";
  cal.valid_until = "2027-06-30";
  cal.made_by = "test \"stand\" run";
  cal.reference_temp_c = 25.0;
  cal.temp_min_c = 20.0;
  cal.temp_max_c = 150.0;
  cal.residual_gravity_g = 0.00047;
  cal.residual_field_nt = 19.3;
  cal.residual_dip_deg = 0.021;
  cal.accelerometer.order = 1;
  cal.accelerometer.matrix[0] =
      Eigen::AngleAxisd(0.004, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() / 16000.0;
  cal.accelerometer.matrix[1] = cal.accelerometer.matrix[0] * -6.1e-5;
  cal.accelerometer.bias[0] = Eigen::Vector3d(64.25, -48.0, 1.0 / 3.0);
  cal.accelerometer.bias[1] = Eigen::Vector3d(0.2, -0.1, 0.15);
  cal.magnetometer.order = 0;
  cal.magnetometer.matrix[0] = Eigen::Matrix3d::Identity() * 0.5;
  cal.magnetometer.bias[0] = Eigen::Vector3d(500.0, -350.0, 220.5);
  cal.id = calibration_id(cal);
  return cal;
}

std::string error_of(const std::string& text) {
  try {
    parse_calibration(text, "tool.cal");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CalibrationFile, ReadsBackToTheSameDoubles) {
  const ToolCalibration cal = sample();
  const ToolCalibration back = parse_calibration(calibration_file_text(cal), "tool.cal");
  EXPECT_EQ(back.id, cal.id);
  EXPECT_EQ(back.serial, cal.serial);
  EXPECT_EQ(back.made_utc, cal.made_utc);
  EXPECT_EQ(back.valid_until, cal.valid_until);
  EXPECT_EQ(back.made_by, cal.made_by);
  EXPECT_EQ(back.temp_min_c, cal.temp_min_c);
  EXPECT_EQ(back.residual_field_nt, cal.residual_field_nt);
  EXPECT_EQ(back.accelerometer.order, 1);
  EXPECT_EQ(back.magnetometer.order, 0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(back.accelerometer.matrix[k], cal.accelerometer.matrix[k]);
    EXPECT_EQ(back.accelerometer.bias[k], cal.accelerometer.bias[k]);
  }
  EXPECT_EQ(back.magnetometer.matrix[0], cal.magnetometer.matrix[0]);
  EXPECT_EQ(calibration_file_text(back), calibration_file_text(cal));
}

TEST(CalibrationFile, TheIdNamesTheContent) {
  ToolCalibration cal = sample();
  EXPECT_EQ(cal.id.rfind("MWD-4471-20261217-", 0), 0u) << cal.id;
  EXPECT_EQ(cal.id.size(), std::string("MWD-4471-20261217-").size() + 8);
  ToolCalibration other = cal;
  other.accelerometer.bias[0][0] += 0.01;
  EXPECT_NE(calibration_id(other), cal.id);
  EXPECT_EQ(calibration_id(sample()), cal.id);
}

// Cut anywhere before its last line, the file is refused (a required key is
// missing, or the TOML itself is broken), never read in part.
TEST(CalibrationFile, ATruncatedFileIsRefusedWhereverItIsCut) {
  const std::string text = calibration_file_text(sample());
  const std::size_t last_line = text.rfind('\n', text.size() - 2);
  int refused = 0, cuts = 0;
  for (std::size_t n = 0; n < last_line; n += 7) {
    ++cuts;
    refused += !error_of(text.substr(0, n)).empty();
  }
  EXPECT_EQ(refused, cuts);
  EXPECT_EQ(error_of(text), "");
}

TEST(CalibrationFile, NonsenseIsRefusedWithTheKeyAndTheReason) {
  const std::string text = calibration_file_text(sample());
  EXPECT_NE(error_of(replaced(text, "b1 = [0.2,", "b1 = [nan,")).find("accelerometer.b1: must hold finite numbers"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(text, "max_c = 150.0", "max_c = 20.0")).find("temperature.max_c: the valid range is empty"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(text, "version = 1", "version = 2")).find("calibration.version"), std::string::npos);
  EXPECT_NE(error_of(replaced(text, "valid_until = \"2027-06-30\"", "valid_until = \"2027-02-30\""))
                .find("calibration.valid_until: must be a date"),
            std::string::npos);
  EXPECT_NE(error_of(text + "\n[magnetometer_extra]\nx = 1\n").find("unknown table"), std::string::npos);
  EXPECT_NE(error_of(replaced(text, "[magnetometer]\norder = 0", "[magnetometer]\norder = 0\nk1_x = [1.0, 0.0, 0.0]"))
                .find("magnetometer.k1_x: unknown key"),
            std::string::npos);
  // K badly conditioned inside the range though sound at 25 degC: its x row
  // falls to nothing at 125 degC.
  ToolCalibration bad = sample();
  bad.accelerometer.matrix[1] = Eigen::Matrix3d::Zero();
  bad.accelerometer.matrix[1].row(0) = -bad.accelerometer.matrix[0].row(0) / 100.0;
  const std::string e = error_of(calibration_file_text(bad));
  EXPECT_NE(e.find("accelerometer"), std::string::npos) << e;
  EXPECT_NE(e.find("badly conditioned"), std::string::npos) << e;
  EXPECT_NE(e.find("tool.cal:"), std::string::npos) << e;
}

// The example in config/ is a valid file whose id is that of its content.
TEST(CalibrationFile, TheExampleFileIsValid) {
  const ToolCalibration cal = read_calibration_file(MWD_EXAMPLE_CALIBRATION);
  EXPECT_EQ(cal.serial, "MWD-4471");
  EXPECT_EQ(cal.id, calibration_id(cal));
  EXPECT_FALSE(cal.check());
}

TEST(CalibrationFile, AMissingOrUnreadableFileSaysSo) {
  try {
    read_calibration_file("/nonexistent/tool.cal");
    FAIL() << "read a file that does not exist";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tool.cal"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mwd::daemon
