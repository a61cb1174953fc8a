#include "daemon/daemon_config.hpp"

#include <gtest/gtest.h>

#include "daemon/base/config_reader.hpp"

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
pipeline = false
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
  EXPECT_FALSE(c.rtu.pipeline);
  EXPECT_TRUE(load_config_string("[link]\nkind = \"rtu\"\n[rtu]\ndevice = \"/dev/ttyS0\"\n", "d.toml").rtu.pipeline)
      << "pipelined polling is the default";
  EXPECT_EQ(c.pipeline.processor.reference_mode, ReferenceMode::sweep_mean);
  // The inline keys are the order-0 calibration K = P * diag(scale): tool x
  // is +sensor y, tool y is -sensor x.
  const Eigen::Matrix3d& k = c.pipeline.calibration.magnetometer.matrix[0];
  EXPECT_EQ(c.pipeline.calibration.magnetometer.order, 0);
  EXPECT_DOUBLE_EQ(k(0, 1), 2.5);
  EXPECT_DOUBLE_EQ(k(1, 0), -2.5);
  EXPECT_DOUBLE_EQ(k(2, 2), 2.5);
  EXPECT_EQ(k(0, 0), 0.0);
  EXPECT_EQ(c.pipeline.calibration.source, ToolCalibration::Source::configuration);
  EXPECT_DOUBLE_EQ(c.pipeline.processor.north.declination_deg, 7.5);
}

// [sim]: the simulated tool's own sensor errors and temperature, and the
// temperature channel of the built-in link.
TEST(DaemonConfig, ReadsTheSimulatedToolsSensorErrorsAndTemperature) {
  const DaemonConfig c = load_config_string(R"([link]
kind = "sim"
[sim]
sensor_errors = "typical"
temperature = true
temperature_start_c = 30.0
temperature_ramp_c_per_min = 2.5
temperature_end_c = 140.0
)",
                                            "sim.toml");
  EXPECT_TRUE(c.sim.temperature);
  EXPECT_EQ(c.sim.model.temperature.start_c, 30.0);
  EXPECT_EQ(c.sim.model.temperature.ramp_c_per_min, 2.5);
  EXPECT_EQ(c.sim.model.temperature.end_c, 140.0);
  EXPECT_FALSE(c.sim.model.accelerometer_errors.perfect());
  EXPECT_TRUE(load_config_string("[link]\nkind = \"sim\"\n", "d.toml").sim.model.magnetometer_errors.perfect());
  try {
    load_config_string("[link]\nkind = \"sim\"\n[sim]\nsensor_errors = \"sloppy\"\n", "bad.toml");
    ADD_FAILURE() << "an unknown error set was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:4: sim.sensor_errors: unknown sensor errors"), std::string::npos)
        << e.what();
  }
}

TEST(DaemonConfig, ErrorsNameFileLineKeyAndReason) {
  EXPECT_EQ(error_of("[sweep]\nsectors = 99\n"), "test.toml:2: sweep.sectors: must be between 3 and 72, got 99");
  EXPECT_EQ(error_of("[sweep]\nsectors = \"twelve\"\n"), "test.toml:2: sweep.sectors: must be a whole number");
  EXPECT_EQ(error_of("[sweep]\nsectorz = 12\n"), "test.toml:2: sweep.sectorz: unknown key");
  EXPECT_EQ(error_of("\n\n[sweeps]\nsectors = 12\n"), "test.toml:3: [sweeps]: unknown table");
  EXPECT_EQ(error_of("[link]\nkind = \"usb\"\n"),
            "test.toml:2: link.kind: must be \"can\", \"rtu\", \"sim\" or \"replay\", got \"usb\"");
  EXPECT_NE(error_of("[fit]\norder = 6\n").find("fit.order"), std::string::npos);
  EXPECT_NE(error_of("[calibration]\naxes = [\"+x\", \"+x\", \"+z\"]\n").find("calibration.axes"), std::string::npos);
  EXPECT_NE(error_of("[display]\nmode = \"rw\"\n").find("test.toml:2: display.mode"), std::string::npos);
  EXPECT_NE(error_of("[link\n").find("test.toml:1:"), std::string::npos);
  // The rtu driver's own limits come through with its key names.
  EXPECT_NE(error_of("[link]\nkind = \"rtu\"\n[rtu]\ndevice = \"/dev/ttyS0\"\nbaud = 9600\npoll_rate_hz = 1000\n")
                .find("rtu.poll_rate_hz"),
            std::string::npos);
}

// [field]: the WMM2025 at the rig's position and date gives the reference
// field and the declination; the vector mode becomes the default.
TEST(DaemonConfig, FieldFromTheModelAtTheRig) {
  const DaemonConfig c = load_config_string(R"(
[field]
latitude_deg = 80.0
longitude_deg = 0.0
date = "2025.0"
utm_zone = "31N"
)",
                                            "field.toml");
  const ProcessorConfig& p = c.pipeline.processor;
  ASSERT_TRUE(c.field.configured);
  EXPECT_TRUE(c.field.uses_model);
  ASSERT_TRUE(p.reference_field);
  // NOAA's published WMM2025 test value at 80 N, 0 E, 0 km, 2025.0.
  EXPECT_NEAR(p.reference_field->total, 55178.5, 0.1);
  EXPECT_NEAR(p.reference_field->dip_deg, 83.21, 0.01);
  EXPECT_NEAR(p.north.declination_deg, 1.28, 0.01);
  EXPECT_EQ(p.reference_mode, ReferenceMode::vector);
  EXPECT_NEAR(p.north.declination_deg, c.field.reference.declination_deg, 1e-12);
  EXPECT_NE(p.north.declination_deg, 0.0);
  ASSERT_TRUE(c.field.grid_convergence_deg);
  EXPECT_NEAR(p.north.grid_convergence_deg, *c.field.grid_convergence_deg, 1e-12);
  EXPECT_NE(c.field.summary.find("WMM2025"), std::string::npos) << c.field.summary;
}

TEST(DaemonConfig, SiteValuesOverrideTheModelAndNorthOverridesBoth) {
  const DaemonConfig c = load_config_string(R"(
[field]
latitude_deg = 57.0
longitude_deg = 2.0
total_nt = 50500.0
declination_deg = 1.25
[north]
grid_convergence_deg = 0.5
)",
                                            "ifr.toml");
  EXPECT_DOUBLE_EQ(c.pipeline.processor.reference_field->total, 50500.0);
  EXPECT_EQ(c.field.reference.total_source, FieldValueSource::configured);
  EXPECT_EQ(c.field.reference.dip_source, FieldValueSource::model);
  EXPECT_DOUBLE_EQ(c.pipeline.processor.north.declination_deg, 1.25);
  EXPECT_DOUBLE_EQ(c.pipeline.processor.north.grid_convergence_deg, 0.5);

  const DaemonConfig manual = load_config_string(
      "[field]\ntotal_nt = 49000.0\ndip_deg = 65.5\n[north]\ndeclination_deg = 3.0\n", "manual.toml");
  EXPECT_TRUE(manual.field.configured);
  EXPECT_FALSE(manual.field.uses_model);
  EXPECT_DOUBLE_EQ(manual.pipeline.processor.reference_field->dip_deg, 65.5);
  EXPECT_DOUBLE_EQ(manual.pipeline.processor.north.declination_deg, 3.0);
  EXPECT_EQ(manual.pipeline.processor.reference_mode, ReferenceMode::vector);

  // Without a reference field the seed's default stays, and so does [north].
  const DaemonConfig none = load_config_string("[north]\ndeclination_deg = -2.0\n", "none.toml");
  EXPECT_FALSE(none.pipeline.processor.reference_field);
  EXPECT_EQ(none.pipeline.processor.reference_mode, ReferenceMode::fixed);
  EXPECT_DOUBLE_EQ(none.pipeline.processor.north.declination_deg, -2.0);
}

TEST(DaemonConfig, FieldErrorsNameTheKey) {
  EXPECT_NE(error_of("[field]\nlatitude_deg = 57.0\n").find("field.longitude_deg"), std::string::npos);
  EXPECT_NE(error_of("[field]\ntotal_nt = 50000.0\n").find("field.dip_deg"), std::string::npos);
  EXPECT_NE(error_of("[field]\nlatitude_deg = 57.0\nlongitude_deg = 2.0\ndate = \"2026-13-01\"\n").find("field.date"),
            std::string::npos);
  EXPECT_NE(error_of("[field]\nutm_zone = \"31N\"\n[reference]\nmode = \"fixed\"\n").find("field.utm_zone"),
            std::string::npos);
  EXPECT_NE(error_of("[reference]\nmode = \"vector\"\n").find("reference field"), std::string::npos);
  EXPECT_NE(error_of("[field]\ntotal_nt = 50000.0\ndip_deg = 60.0\n[vector]\nenabled = false\n").find("vector.enabled"),
            std::string::npos);
  EXPECT_NE(error_of("[qc]\nfield_tolerance_nt = -1.0\n").find("qc.field_tolerance_nt"), std::string::npos);
  EXPECT_NE(error_of("[station_survey]\nstill_time_s = 0.0\n").find("station_survey.still_time_s"), std::string::npos);
  EXPECT_NE(error_of("[vector]\nmax_stations = 0\n").find("vector.max_stations"), std::string::npos);
}

// Bounds and rules that core checks (core/config_problem.hpp) come back as
// the reader's own errors: file, line, key and reason.
TEST(DaemonConfig, CoreProblemsNameFileLineAndKey) {
  // The reader allows 45; core's bound excludes it.
  EXPECT_EQ(error_of("[survey]\nazimuth_min_inclination_deg = 45.0\n"),
            "test.toml:2: survey.azimuth_min_inclination_deg: must be in [0, 45)");
  EXPECT_EQ(error_of("[survey]\ngravity_toolface_min_inclination_deg = 45\n"),
            "test.toml:2: survey.gravity_toolface_min_inclination_deg: must be in [0, 45)");
  EXPECT_EQ(error_of("[fit]\norder = 6\n"),
            "test.toml:2: fit.order: order 6 needs at least 13 sectors (2N+1), but sweep.sectors is 12");
  EXPECT_EQ(error_of("[sweep]\nsectors = 8\n[fit]\norder = 4\n"),
            "test.toml:4: fit.order: order 4 needs at least 9 sectors (2N+1), but sweep.sectors is 8");
  EXPECT_EQ(error_of("\n[reference]\nmode = \"vector\"\n"),
            "test.toml:3: reference.mode: \"vector\" needs a reference field: give [field] latitude_deg and "
            "longitude_deg (WMM2025), or total_nt and dip_deg");
  EXPECT_EQ(error_of("[field]\ntotal_nt = 50000.0\ndip_deg = 60.0\n[vector]\nenabled = false\n"),
            "test.toml:5: vector.enabled: reference.mode = \"vector\" needs the vector model");
}

// Every setting core checks has its key in mwdd.toml, one the reader knows,
// except the two the file does not set.
TEST(DaemonConfig, EveryCoreSettingHasAKeyTheReaderKnows) {
  for (int i = 0; i < kSettingCount; ++i) {
    const auto s = static_cast<Setting>(i);
    const auto key = config_key_of(s);
    if (s == Setting::qc_gravity_reference_g || s == Setting::max_frame_rate_hz) {
      EXPECT_FALSE(key) << to_string(s);
      continue;
    }
    ASSERT_TRUE(key) << to_string(s);
    const std::string dotted = std::string(key->table) + "." + key->key;
    // A value of the wrong type: the reader names the key (an unknown one would say so).
    const std::string error = error_of("[" + std::string(key->table) + "]\n" + key->key + " = [1]\n");
    EXPECT_NE(error.find("test.toml:2: " + dotted + ": "), std::string::npos) << to_string(s) << ": " << error;
    EXPECT_EQ(error.find("unknown key"), std::string::npos) << to_string(s) << ": " << error;
  }
}

// A message about a value the [field] table resolved names the key it came from.
TEST(DaemonConfig, FieldValuesNameTheKeyTheyCameFrom) {
  const DaemonConfig c = load_config_string(
      "[field]\nlatitude_deg = 57.0\nlongitude_deg = 2.0\ntotal_nt = 50500.0\nutm_zone = \"31N\"\n", "f.toml");
  EXPECT_STREQ(field_key_of(c.field, FieldValue::total), "total_nt");
  EXPECT_STREQ(field_key_of(c.field, FieldValue::dip), "latitude_deg");
  EXPECT_STREQ(field_key_of(c.field, FieldValue::declination), "latitude_deg");
  EXPECT_STREQ(field_key_of(c.field, FieldValue::grid_convergence), "utm_zone");
}

}  // namespace
}  // namespace mwd::daemon
