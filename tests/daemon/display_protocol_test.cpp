#include "daemon/display_protocol.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/synthetic_tool.hpp"

namespace mwd::daemon {
namespace {

using nlohmann::json;

TEST(DisplayProtocol, SurveyLineIsOneJsonObjectWithTheDocumentedFields) {
  ProcessorConfig cfg;
  cfg.north.declination_deg = 5.0;
  FrameProcessor proc(cfg);
  test::SyntheticTool tool(1);
  test::SyntheticStation st;
  st.inclination_deg = 45.0;
  st.azimuth_deg = 359.0;
  const ProcessedFrame p = proc.process(tool.frame(st, 90.0, 1'000'000));
  char buf[OutputLine::kCapacity];
  const std::size_t n = format_survey(p, 0, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  ASSERT_EQ(buf[n - 1], '\n');
  ASSERT_EQ(std::string_view(buf, n - 1).find('\n'), std::string_view::npos);
  const json j = json::parse(std::string_view(buf, n));
  EXPECT_EQ(j["class"], "SURVEY");
  EXPECT_EQ(j["valid"], true);
  EXPECT_NEAR(j["inc"].get<double>(), 45.0, 1e-3);
  EXPECT_NEAR(j["azi_raw"]["mag"].get<double>(), 359.0, 1e-3);
  EXPECT_NEAR(j["azi_raw"]["true"].get<double>(), 4.0, 1e-3);
  EXPECT_EQ(j["toolface_kind"], "gravity");
  EXPECT_TRUE(j["fit_id"].is_null());
  EXPECT_EQ(j["flags"]["no_fit"], true);
  EXPECT_EQ(j["flags"]["fit_stale"], false);
  EXPECT_EQ(j["time"].get<std::string>().size(), 27u);  // 2026-12-14T04:05:06.789123Z
}

// With a reference field and a vector solution: the vector azimuth, the
// model, the QC errors, the VECTOR line; all within the line buffer.
TEST(DisplayProtocol, VectorModelQcAndVectorLines) {
  ProcessorConfig cfg;
  cfg.reference_mode = ReferenceMode::vector;
  cfg.reference_field = EarthField{50000.0, 60.0};
  cfg.station.window_frames = 360;
  FrameProcessor proc(cfg);
  test::SyntheticTool tool(3);
  test::SyntheticStation st;
  st.field = {50000.0, 60.0};
  st.interference.bias = Eigen::Vector3d(4000.0, 6200.0, 2000.0);
  st.gravity_noise = 0.0005;
  st.field_noise = 20.0;
  char buf[OutputLine::kCapacity];
  bool vector_seen = false;
  for (const Frame& f : tool.rotation(st, 360, 0.37)) {
    const ProcessedFrame p = proc.process(f);
    if (p.vector_event == VectorEvent::none) continue;
    const std::size_t n = format_vector(proc, p.vector_event, f.utc_ns, buf, sizeof buf);
    ASSERT_GT(n, 0u);
    const json v = json::parse(std::string_view(buf, n));
    EXPECT_EQ(v["class"], "VECTOR");
    EXPECT_EQ(v["event"], "installed");
    EXPECT_EQ(v["accepted"], true);
    EXPECT_NEAR(v["solve"]["bias_x"].get<double>(), 4000.0, 50.0);
    EXPECT_NEAR(v["in_force"]["bias_y"].get<double>(), 6200.0, 50.0);
    EXPECT_EQ(v["solve"]["weak"], false);
    EXPECT_NEAR(v["reference"]["total"].get<double>(), 50000.0, 1e-6);
    vector_seen = true;
  }
  ASSERT_TRUE(vector_seen);
  const ProcessedFrame p = proc.process(tool.frame(st, 45.0, tool.now_ns() + 10'000'000));
  const std::size_t n = format_survey(p, proc.compensator().fit().id, buf, sizeof buf);
  ASSERT_GT(n, 0u);
  const json j = json::parse(std::string_view(buf, n));
  EXPECT_EQ(j["model"], "vector+polynomial");
  EXPECT_NEAR(j["azi_vec"]["mag"].get<double>(), 30.0, 0.5);
  EXPECT_NEAR(j["b_vec"].get<double>(), 50000.0, 150.0);
  EXPECT_EQ(j["qc"]["pass"], true);
  EXPECT_LT(std::abs(j["qc"]["b_err"].get<double>()), 300.0);
  EXPECT_EQ(j["flags"]["qc_field"], false);
  RecordProperty("survey_line_bytes", static_cast<int>(n));
  EXPECT_LT(n, OutputLine::kCapacity * 3 / 4);  // room to grow

  // Without a reference field the field checks are null, not a pass.
  FrameProcessor plain{ProcessorConfig{}};
  const ProcessedFrame q = plain.process(tool.frame(st, 45.0, tool.now_ns() + 10'000'000));
  const json k = json::parse(std::string_view(buf, format_survey(q, 0, buf, sizeof buf)));
  EXPECT_TRUE(k["azi_vec"].is_null());
  EXPECT_TRUE(k["qc"]["b_err"].is_null());
  EXPECT_TRUE(k["qc"]["dip_err"].is_null());
  EXPECT_FALSE(k["qc"]["g_err"].is_null());
  EXPECT_EQ(k["model"], "none");
}

TEST(DisplayProtocol, InvalidFrameSaysWhy) {
  FrameProcessor proc(ProcessorConfig{});
  Frame f;
  f.h = {1, 2, 3};
  const ProcessedFrame p = proc.process(f);
  char buf[OutputLine::kCapacity];
  const json j = json::parse(std::string_view(buf, format_survey(p, 0, buf, sizeof buf)));
  EXPECT_EQ(j["valid"], false);
  EXPECT_EQ(j["reason"], "accelerometer vector is zero");
}

TEST(DisplayProtocol, StatusAndErrorLinesParse) {
  StatusReport s;
  s.link_description = "rtu /dev/ttyUSB0";
  s.link_error = "timeout \"x\"";
  s.link.crc_errors = 3;
  char buf[OutputLine::kCapacity];
  const json st = json::parse(std::string_view(buf, format_status(s, buf, sizeof buf)));
  EXPECT_EQ(st["class"], "STATUS");
  EXPECT_EQ(st["link"]["crc_errors"], 3);
  EXPECT_EQ(st["state"]["writable"], true);
  s.state_writable = false;
  s.surveys_refused = 2;
  s.link_error.assign(200, 'e');  // a long link error leaves room for the rest
  const json bad = json::parse(std::string_view(buf, format_status(s, buf, sizeof buf)));
  EXPECT_EQ(bad["state"]["writable"], false);
  EXPECT_EQ(bad["state"]["surveys_refused"], 2);
  const json e = json::parse(std::string_view(buf, format_error("bad command", "not valid JSON", buf, sizeof buf)));
  EXPECT_EQ(e["class"], "ERROR");
}

}  // namespace
}  // namespace mwd::daemon
