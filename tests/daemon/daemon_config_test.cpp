#include "daemon/daemon_config.hpp"

#include <gtest/gtest.h>

#include "daemon/config_reader.hpp"

namespace mwd::daemon {
namespace {

std::string error_of(const std::string& toml) {
  try {
    load_config_string(toml, "test.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonConfig, DefaultsWithAnEmptyFile) {
  const DaemonConfig c = load_config_string("", "empty.toml");
  EXPECT_EQ(c.link, LinkKind::sim);
  EXPECT_EQ(c.pipeline.processor.sweep.sectors, 12);
  EXPECT_EQ(c.pipeline.processor.sweep.order, 3);
  EXPECT_EQ(c.display.path, "/run/mwdd/display.sock");
  EXPECT_EQ(c.display.mode, 0660u);
}

TEST(DaemonConfig, ReadsLinksCalibrationAndReference) {
  const DaemonConfig c = load_config_string(R"(
[link]
kind = "rtu"
[rtu]
device = "/dev/ttyUSB0"
baud = 115200
parity = "N"
poll_rate_hz = 50
[calibration]
accelerometer_scale = [6.103515625e-05, 6.103515625e-05, 6.103515625e-05]
magnetometer_scale = [2.5, 2.5, 2.5]
axes = ["+y", "-x", "+z"]
[reference]
mode = "sweep-mean"
[north]
declination_deg = 7.5
)",
                                            "rtu.toml");
  EXPECT_EQ(c.link, LinkKind::rtu);
  EXPECT_EQ(c.rtu.serial.baud, 115200);
  EXPECT_EQ(c.rtu.serial.parity, 'N');
  EXPECT_EQ(c.pipeline.processor.reference_mode, ReferenceMode::sweep_mean);
  EXPECT_DOUBLE_EQ(c.pipeline.calibration.magnetometer.scale.x(), 2.5);
  EXPECT_EQ(c.pipeline.calibration.axes.to_string(), "[+y, -x, +z]");
  EXPECT_DOUBLE_EQ(c.pipeline.processor.north.declination_deg, 7.5);
}

TEST(DaemonConfig, ErrorsNameFileLineKeyAndReason) {
  EXPECT_EQ(error_of("[sweep]\nsectors = 99\n"), "test.toml:2: sweep.sectors: must be between 3 and 72, got 99");
  EXPECT_EQ(error_of("[sweep]\nsectors = \"twelve\"\n"), "test.toml:2: sweep.sectors: must be a whole number");
  EXPECT_EQ(error_of("[sweep]\nsectorz = 12\n"), "test.toml:2: sweep.sectorz: unknown key");
  EXPECT_EQ(error_of("\n\n[sweeps]\nsectors = 12\n"), "test.toml:3: [sweeps]: unknown table");
  EXPECT_EQ(error_of("[link]\nkind = \"usb\"\n"), "test.toml:2: link.kind: must be \"can\", \"rtu\" or \"sim\", got \"usb\"");
  EXPECT_NE(error_of("[fit]\norder = 6\n").find("fit.order"), std::string::npos);
  EXPECT_NE(error_of("[calibration]\naxes = [\"+x\", \"+x\", \"+z\"]\n").find("calibration.axes"), std::string::npos);
  EXPECT_NE(error_of("[display]\nmode = \"rw\"\n").find("test.toml:2: display.mode"), std::string::npos);
  EXPECT_NE(error_of("[link\n").find("test.toml:1:"), std::string::npos);
  // The rtu driver's own limits come through with its key names.
  EXPECT_NE(error_of("[link]\nkind = \"rtu\"\n[rtu]\ndevice = \"/dev/ttyS0\"\nbaud = 9600\npoll_rate_hz = 1000\n")
                .find("rtu.poll_rate_hz"),
            std::string::npos);
}

}  // namespace
}  // namespace mwd::daemon
