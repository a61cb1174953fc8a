// The calibration in force in mwdd: [calibration] file is loaded and refused
// as the issue asks, a frame is calibrated at the temperature it carries (the
// reference without one), the calibration's QC reaches SURVEY, STATUS and the
// station survey, and a saved fit made under another calibration is dropped.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "core/calibration.hpp"
#include "daemon/base/calibration_file.hpp"
#include "daemon/base/config_reader.hpp"
#include "daemon/daemon_config.hpp"
#include "daemon/display_protocol.hpp"
#include "daemon/fit_state.hpp"
#include "daemon/frame_stage.hpp"
#include "text/utc_time.hpp"

namespace mwd::daemon {
namespace {

// A calibration with a temperature term in both triads, valid 20..150 degC
// until 2027-06-30.
ToolCalibration drifting_calibration() {
  ToolCalibration cal;
  cal.serial = "MWD-4471";
  cal.made_utc = "2026-12-17T10:00:00Z";
  cal.valid_until = "2027-06-30";
  cal.made_by = "calibration_in_force_test";
  cal.reference_temp_c = 25.0;
  cal.temp_min_c = 20.0;
  cal.temp_max_c = 150.0;
  cal.accelerometer.order = 1;
  cal.accelerometer.matrix[0] =
      Eigen::AngleAxisd(0.004, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() / 16384.0;
  cal.accelerometer.matrix[1] = cal.accelerometer.matrix[0] * -6e-5;
  cal.accelerometer.bias[0] = Eigen::Vector3d(64.0, -48.0, 30.0);
  cal.accelerometer.bias[1] = Eigen::Vector3d(0.2, -0.1, 0.15);
  cal.magnetometer.order = 1;
  cal.magnetometer.matrix[0] = Eigen::Matrix3d::Identity() * 2.5;
  cal.magnetometer.matrix[1] = Eigen::Matrix3d::Identity() * 2.5 * 4e-5;
  cal.magnetometer.bias[0] = Eigen::Vector3d(100.0, -70.0, 40.0);
  cal.magnetometer.bias[1] = Eigen::Vector3d(0.3, -0.2, 0.1);
  cal.id = calibration_id(cal);
  cal.valid_until_end_utc_ns = *text::parse_utc_time("2027-07-01T00:00:00Z");  // as the file reader sets it
  return cal;
}

class CalibrationInForce : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mwd-cal-in-force-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    cal_path_ = (dir_ / "tool.cal").string();
    std::ofstream(cal_path_) << calibration_file_text(drifting_calibration());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string config_with(const std::string& calibration_table) const {
    return "[link]\nkind = \"sim\"\n[calibration]\n" + calibration_table;
  }
  std::string error_of(const std::string& text) const {
    try {
      load_config_string(text, "mwdd.toml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path dir_;
  std::string cal_path_;
};

TEST_F(CalibrationInForce, AFileIsLoadedWithItsIdAndText) {
  const DaemonConfig c = load_config_string(config_with("file = \"" + cal_path_ + "\"\n"), "mwdd.toml");
  const ToolCalibration want = drifting_calibration();
  EXPECT_EQ(c.pipeline.calibration.id, want.id);
  EXPECT_EQ(c.pipeline.calibration.source, ToolCalibration::Source::file);
  EXPECT_EQ(c.pipeline.calibration.accelerometer.order, 1);
  EXPECT_EQ(c.calibration_file_text, calibration_file_text(want));
  EXPECT_EQ(c.pipeline.calibration.valid_until_end_utc_ns, want.valid_until_end_utc_ns);
  // The recorded text stands in for the file: a replay calibrates as the run did.
  std::filesystem::remove(cal_path_);
  const DaemonConfig again = load_config_string(c.resolved_toml, "recorded", std::nullopt, &c.calibration_file_text);
  EXPECT_EQ(again.pipeline.calibration.id, want.id);
}

// The last day int64 nanoseconds can hold: its end would overflow, so the
// calibration never expires rather than at some wrapped-round time.
TEST_F(CalibrationInForce, AValidUntilAtTheEndOfTimeNeverExpires) {
  ToolCalibration far = drifting_calibration();
  far.valid_until = "2262-04-11";
  far.id = calibration_id(far);
  const ToolCalibration back = parse_calibration(calibration_file_text(far), "far.cal");
  EXPECT_EQ(back.valid_until_end_utc_ns, std::numeric_limits<std::int64_t>::max());
  EXPECT_FALSE(back.qc(30.0, *text::parse_utc_time("2262-04-11T23:00:00Z")).expired);
}

TEST_F(CalibrationInForce, TheFileAndTheInlineKeysAreRefusedTogether) {
  for (const char* key : {"accelerometer_offset = [0.0, 0.0, 0.0]", "magnetometer_scale = [2.5, 2.5, 2.5]",
                          "axes = [\"+y\", \"-x\", \"+z\"]"}) {
    const std::string e = error_of(config_with("file = \"" + cal_path_ + "\"\n" + key + "\n"));
    EXPECT_NE(e.find(std::string(key).substr(0, std::string(key).find(' '))), std::string::npos) << e;
    EXPECT_NE(e.find("may not be given with [calibration] file"), std::string::npos) << e;
  }
}

TEST_F(CalibrationInForce, ABadFileIsRefusedAtStartUpWithTheKeyAndTheReason) {
  EXPECT_NE(error_of(config_with("file = \"tool.cal\"\n")).find("must be an absolute path"), std::string::npos);
  const std::string missing = error_of(config_with("file = \"" + (dir_ / "none.cal").string() + "\"\n"));
  EXPECT_NE(missing.find("calibration.file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("none.cal"), std::string::npos) << missing;
  // Truncated: cut before the magnetometer.
  std::string text = calibration_file_text(drifting_calibration());
  std::ofstream(cal_path_, std::ios::trunc) << text.substr(0, text.find("[magnetometer]"));
  const std::string truncated = error_of(config_with("file = \"" + cal_path_ + "\"\n"));
  EXPECT_NE(truncated.find("is refused"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("magnetometer.order: missing"), std::string::npos) << truncated;
  // Edited into nonsense: a NaN in K.
  const auto at = text.find("k0_y = [");
  std::ofstream(cal_path_, std::ios::trunc)
      << text.substr(0, at) + "k0_y = [nan, 1.0, 0.0]\n" + text.substr(text.find('\n', at) + 1);
  const std::string nan = error_of(config_with("file = \"" + cal_path_ + "\"\n"));
  EXPECT_NE(nan.find("accelerometer.k0_y: must hold finite numbers"), std::string::npos) << nan;
}

// The inline keys are the order-0 calibration and give exactly the bits of
// offset, scale and axis map (the golden replays rest on this).
TEST(OrderZeroCalibration, GivesTheInlineKeysBitForBit) {
  SensorCalibration s;
  s.accelerometer.offset = Eigen::Vector3d(12.5, -3.0, 0.25);
  s.accelerometer.scale = Eigen::Vector3d(6.103515625e-05, 6.2e-05, 6.0e-05);
  s.magnetometer.offset = Eigen::Vector3d(-40.0, 17.0, 3.5);
  s.magnetometer.scale = Eigen::Vector3d(2.5, 2.4, 2.6);
  s.axes = AxisMap::parse({"+y", "-x", "+z"});
  const ToolCalibration t = order_zero_calibration(s);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> counts(-32768, 32767);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d raw(counts(rng), counts(rng), counts(rng));
    for (const double temp : {-20.0, 25.0, 150.0}) {
      const Eigen::Vector3d g = t.gravity(raw, temp), h = t.field(raw, temp);
      const Eigen::Vector3d g0 = s.gravity(raw), h0 = s.field(raw);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(g[k] + 0.0, g0[k] + 0.0) << raw.transpose();
        EXPECT_EQ(h[k] + 0.0, h0[k] + 0.0) << raw.transpose();
      }
    }
  }
  // Other inline values are another calibration: a fit saved under them is not this one's.
  SensorCalibration other = s;
  other.magnetometer.offset.x() += 1.0;
  EXPECT_NE(order_zero_calibration(other).id, t.id);
  EXPECT_EQ(order_zero_calibration(s).id, t.id);
  EXPECT_EQ(t.id.rfind("config-", 0), 0u) << t.id;
}

class NullSink final : public LineSink {
 public:
  std::string survey;

 protected:
  void line(LineClass cls, std::int64_t, Format format, const void* ctx) noexcept override {
    char buf[OutputLine::kCapacity];
    const std::size_t n = format(ctx, buf, sizeof buf);
    if (cls == LineClass::survey) survey.assign(buf, n);
  }
};

drivers::RawFrame frame_at(std::int16_t temperature, std::int64_t utc_ns) {
  drivers::RawFrame f;
  f.seq = 1;
  f.utc_ns = utc_ns;
  f.mono_ns = 1'000'000'000;
  f.g = {16000, 2500, -3000};
  f.h = {8000, -4000, 15000};
  f.temperature = temperature;
  return f;
}

TEST(FrameStageCalibration, CalibratesAtTheFramesTemperatureOrTheReference) {
  const ToolCalibration cal = drifting_calibration();
  ProcessorConfig pc;
  FrameStage stage(cal, pc);
  NullSink sink;
  const std::int64_t in_date = *text::parse_utc_time("2027-01-10T08:00:00Z");
  const Eigen::Vector3d raw_g(16000, 2500, -3000), raw_h(8000, -4000, 15000);

  // 87.5 degC on the wire (8750): K(87.5) (raw - b(87.5)), as `apply` computes it.
  const ProcessedFrame& p = stage.process(frame_at(8750, in_date), true, sink);
  EXPECT_EQ(p.frame.g, cal.gravity(raw_g, 87.5));
  EXPECT_EQ(p.frame.h, cal.field(raw_h, 87.5));
  EXPECT_TRUE(p.frame.calibration.temperature_known);
  EXPECT_FALSE(p.frame.calibration.flagged());
  auto j = nlohmann::json::parse(sink.survey);
  EXPECT_DOUBLE_EQ(j["temp_c"].get<double>(), 87.5);
  EXPECT_FALSE(j["flags"]["calibration_temperature"].get<bool>());
  EXPECT_FALSE(j["flags"]["calibration_expired"].get<bool>());

  // No temperature on the link: the reference temperature, and said so.
  const ProcessedFrame& q = stage.process(frame_at(drivers::kNoTemperature, in_date), true, sink);
  EXPECT_EQ(q.frame.g, cal.gravity(raw_g, 25.0));
  EXPECT_FALSE(q.frame.calibration.temperature_known);
  j = nlohmann::json::parse(sink.survey);
  EXPECT_TRUE(j["temp_c"].is_null());
  StatusReport s;
  s.calibration = calibration_status(cal);
  s.calibration.has_frame = true;
  s.calibration.last = q.frame.calibration;
  char buf[OutputLine::kCapacity];
  auto status = nlohmann::json::parse(std::string(buf, format_status(s, buf, sizeof buf)));
  EXPECT_EQ(status["calibration"]["id"], cal.id);
  EXPECT_EQ(status["calibration"]["serial"], "MWD-4471");
  EXPECT_EQ(status["calibration"]["valid_until"], "2027-06-30");
  EXPECT_EQ(status["calibration"]["temperature_source"], "reference");
  EXPECT_DOUBLE_EQ(status["calibration"]["temperature_c"].get<double>(), 25.0);

  // 151 degC: outside 20..150, flagged (not refused: the survey is still computed).
  const ProcessedFrame& hot = stage.process(frame_at(15100, in_date), true, sink);
  EXPECT_TRUE(hot.frame.calibration.out_of_range);
  EXPECT_TRUE(hot.survey.ok());
  j = nlohmann::json::parse(sink.survey);
  EXPECT_TRUE(j["flags"]["calibration_temperature"].get<bool>());
  // The last second of the valid-until day is in date; the next day is not.
  EXPECT_FALSE(stage.process(frame_at(3000, *text::parse_utc_time("2027-06-30T23:59:59Z")), true, sink)
                   .frame.calibration.expired);
  EXPECT_TRUE(stage.process(frame_at(3000, *text::parse_utc_time("2027-07-01T00:00:00Z")), true, sink)
                  .frame.calibration.expired);
  j = nlohmann::json::parse(sink.survey);
  EXPECT_TRUE(j["flags"]["calibration_expired"].get<bool>());
  EXPECT_EQ(stage.snapshot(5).calibration_expired, true);
}

TEST(FrameStageCalibration, TheStationSurveyCarriesTheCalibrationsId) {
  const ToolCalibration cal = drifting_calibration();
  FrameStage stage(cal, ProcessorConfig{});
  EXPECT_EQ(stage.station_survey().calibration(), cal.id);
}

TEST(SavedFitCalibration, AFitMadeUnderAnotherCalibrationIsNotUsed) {
  const ToolCalibration file_cal = drifting_calibration();
  const ToolCalibration inline_cal = order_zero_calibration(SensorCalibration{});
  FitState st;
  st.fit.id = 3;
  st.fit.polynomial.order = 1;
  st.calibration_id = file_cal.id;
  // Saved, read back: the id survives.
  const FitStateLoad back = parse_fit_state(serialize_fit_state(st));
  ASSERT_TRUE(back.state) << back.error;
  EXPECT_EQ(back.state->calibration_id, file_cal.id);
  EXPECT_EQ(calibration_mismatch(*back.state, file_cal), "");
  const std::string why = calibration_mismatch(*back.state, inline_cal);
  EXPECT_NE(why.find(file_cal.id), std::string::npos) << why;
  EXPECT_NE(why.find(inline_cal.id), std::string::npos) << why;
  // A file from before calibration ids: taken as the inline keys', never a file's.
  st.calibration_id.clear();
  EXPECT_EQ(calibration_mismatch(st, inline_cal), "");
  EXPECT_NE(calibration_mismatch(st, file_cal), "");
}

}  // namespace
}  // namespace mwd::daemon
