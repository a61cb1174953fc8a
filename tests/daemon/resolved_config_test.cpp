// The resolved configuration a recording keeps: every setting explicit, so
// that it loads back to the same configuration whatever the defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "daemon/base/config_reader.hpp"
#include "daemon/config_diff.hpp"
#include "daemon/daemon_config.hpp"
#include "daemon/display_protocol.hpp"

namespace mwd::daemon {
namespace {

constexpr const char* kSite = R"(
[link]
kind = "rtu"
[rtu]
device = "/dev/ttyUSB0"
baud = 19200
[calibration]
accelerometer_offset = [1.5, -2.0, 0.25]
magnetometer_scale = [2.5, 2.4, 2.6]
axes = ["+y", "-x", "+z"]
[field]
latitude_deg = 57.15
longitude_deg = 2.1
[qc]
dip_tolerance_deg = 0.1
[plc]
allow = ["10.0.0.0/8"]
)";

TEST(ResolvedConfig, LoadsBackToTheSameConfiguration) {
  const DaemonConfig a = load_config_string(kSite, "site.toml", 2026.5);
  const DaemonConfig b = load_config_string(a.resolved_toml, "resolved.toml");
  EXPECT_EQ(a.resolved_toml, b.resolved_toml);
  EXPECT_TRUE(config_differences(a.resolved_toml, b.resolved_toml).empty());
  EXPECT_EQ(b.link, LinkKind::rtu);
  EXPECT_EQ(b.rtu.serial.baud, 19200);
  EXPECT_EQ(b.pipeline.calibration.accelerometer.bias[0].x(), 1.5);
  EXPECT_EQ(b.pipeline.calibration.magnetometer.matrix[0](0, 1), 2.4);  // tool x = +sensor y
  EXPECT_EQ(b.pipeline.calibration.id, a.pipeline.calibration.id);
  EXPECT_EQ(b.pipeline.processor.qc.dip_tolerance_deg, 0.1);
  // Values the file left out are written out too, at their defaults.
  EXPECT_NE(a.resolved_toml.find("sectors = 12"), std::string::npos) << a.resolved_toml;
  EXPECT_EQ(b.pipeline.processor.sweep.sectors, a.pipeline.processor.sweep.sectors);
  // The reference field is the same to the last bit: the same model, the same date.
  EXPECT_EQ(b.field.reference.total_nt, a.field.reference.total_nt);
  EXPECT_EQ(b.field.reference.dip_deg, a.field.reference.dip_deg);
  EXPECT_EQ(b.pipeline.processor.north.declination_deg, a.pipeline.processor.north.declination_deg);
}

TEST(ResolvedConfig, KeepsTheDateTheModelWasEvaluatedFor) {
  // No [field] date: the model is evaluated for "today" (here 2026.25), and
  // the resolved configuration says so, so a replay next year gets the same field.
  const DaemonConfig a = load_config_string(kSite, "site.toml", 2026.25);
  EXPECT_EQ(a.field.decimal_year, 2026.25);
  EXPECT_NE(a.resolved_toml.find("date = \"2026.25\""), std::string::npos) << a.resolved_toml;
  const DaemonConfig later = load_config_string(a.resolved_toml, "resolved.toml", 2030.0);
  EXPECT_EQ(later.field.decimal_year, 2026.25);
  EXPECT_EQ(later.field.reference.total_nt, a.field.reference.total_nt);
  // A file evaluated on another day differs exactly there.
  const DaemonConfig other = load_config_string(kSite, "site.toml", 2027.0);
  const auto d = config_differences(a.resolved_toml, other.resolved_toml);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "field.date");
}

TEST(ResolvedConfig, DifferencesNameTheKeyAndBothValues) {
  const DaemonConfig a = load_config_string("[qc]\ndip_tolerance_deg = 0.25\n", "a.toml");
  const DaemonConfig b =
      load_config_string("[qc]\ndip_tolerance_deg = 0.2\n[field]\ntotal_nt = 50312.0\ndip_deg = 60.41\n", "b.toml");
  const auto d = config_differences(a.resolved_toml, b.resolved_toml);
  bool dip = false, total = false;
  for (const auto& x : d) {
    if (x.key == "qc.dip_tolerance_deg") dip = x.recorded == "0.25" && x.now == "0.2";
    if (x.key == "field.total_nt") total = x.recorded == "(absent)" && x.now == "50312";
  }
  EXPECT_TRUE(dip && total);
}

TEST(ReplayConfig, NeverPassesForLiveData) {
  // Defaults: its own state directory, no recording.
  const DaemonConfig c = load_config_string(
      "[link]\nkind = \"replay\"\n[replay]\nrecordings = [\"/nonexistent\"]\nprocessing = \"configured\"\n", "r.toml");
  EXPECT_EQ(c.state_directory, kReplayStateDirectory);
  EXPECT_FALSE(c.record.enabled);
  EXPECT_TRUE(c.plc.map.replay);
  EXPECT_TRUE(c.pipeline.replay);
  EXPECT_DOUBLE_EQ(c.replay.speed, 1.0);
  // The recorded processing needs the recording itself.
  try {
    load_config_string("[link]\nkind = \"replay\"\n[replay]\nrecordings = [\"/nonexistent\"]\n", "r.toml");
    FAIL() << "a missing recording was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent: no such recording"), std::string::npos) << e.what();
  }
}

TEST(DisplayProtocol, MarkReplayAddsTheLastMember) {
  char line[64] = "{\"class\":\"SURVEY\",\"seq\":3}\n";
  const std::size_t n = mark_replay(line, std::strlen(line), sizeof line);
  EXPECT_EQ(std::string(line, n), "{\"class\":\"SURVEY\",\"seq\":3,\"replay\":true}\n");
  char tight[32] = "{\"class\":\"SURVEY\",\"seq\":3}\n";
  EXPECT_EQ(mark_replay(tight, std::strlen(tight), std::strlen(tight) + 4),
            std::strlen(tight));  // does not fit: unchanged
}

}  // namespace
}  // namespace mwd::daemon
