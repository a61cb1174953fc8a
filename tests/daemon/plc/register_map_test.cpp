#include "daemon/plc/register_map.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

namespace mwd::daemon::plc {
namespace {

constexpr std::int64_t kNow = 100'000'000'000;

Snapshot survey_frame() {
  Snapshot s;
  s.seq = 70000;
  s.frames = 70000;                // heartbeat wraps: 70000 mod 65536 = 4464
  s.mono_ns = kNow - 250'000'000;  // 250 ms old
  s.valid = true;
  s.azimuth_defined = true;
  s.inclination_deg = 89.996;
  s.azimuth_raw_deg = 359.996;  // rounds to 36000 -> 0
  s.azimuth_raw_true_deg = -0.5;
  s.azimuth_raw_grid_deg = 725.25;
  s.azimuth_deg = 30.004;
  s.azimuth_true_deg = 33.5;
  s.azimuth_grid_deg = 32.75;
  s.toolface_deg = 123.456;
  s.gravity_toolface_deg = 123.456;
  s.magnetic_toolface_deg = 200.0;
  s.total_gravity = 1.00012;
  s.total_field = 48765.0;
  s.dip_deg = -62.345;
  s.has_fit = true;
  s.fit_id = 65537;
  s.fit_residual_rms_deg = 0.0456;
  s.sectors_filled = 9;
  s.sectors = 12;
  return s;
}

RegisterImage build(const Snapshot& s, bool link, PlcMapConfig cfg = {}, PlcCounters counters = {}) {
  RegisterImage r;
  r.fill(0xABCD);
  build_register_image({s, link, kNow, counters}, cfg, r);
  return r;
}

float float_at(const RegisterImage& r, std::uint16_t at, WordOrder o) {
  const std::uint32_t hi = o == WordOrder::big ? r[at] : r[at + 1u];
  const std::uint32_t lo = o == WordOrder::big ? r[at + 1u] : r[at];
  return std::bit_cast<float>(hi << 16 | lo);
}

TEST(PlcRegisterMap, ScalesAFrame) {
  const RegisterImage r = build(survey_frame(), true);
  EXPECT_EQ(r[reg::status],
            status_bit::data_valid | status_bit::fit_valid | status_bit::link_up | status_bit::frame_received);
  EXPECT_EQ(r[reg::heartbeat], 4464);
  EXPECT_EQ(r[reg::data_age_ms], 250);
  EXPECT_EQ(r[reg::map_version], kMapVersion);
  EXPECT_EQ(r[reg::fit_id], 1);  // low 16 bits
  EXPECT_EQ(r[reg::sweep_coverage_pct], 75);
  EXPECT_EQ(r[reg::sectors_filled], 9);
  EXPECT_EQ(r[reg::sectors], 12);
  EXPECT_EQ(r[reg::inclination], 9000);
  EXPECT_EQ(r[reg::azimuth_raw_mag], 0);
  EXPECT_EQ(r[reg::azimuth_raw_true], 35950);
  EXPECT_EQ(r[reg::azimuth_raw_grid], 525);
  EXPECT_EQ(r[reg::azimuth_mag], 3000);
  EXPECT_EQ(r[reg::azimuth_true], 3350);
  EXPECT_EQ(r[reg::azimuth_grid], 3275);
  EXPECT_EQ(r[reg::toolface], 12346);
  EXPECT_EQ(r[reg::toolface_kind], 0);
  EXPECT_EQ(r[reg::magnetic_toolface], 20000);
  EXPECT_EQ(r[reg::total_gravity], 10001);
  EXPECT_EQ(r[reg::total_field], 4877);
  EXPECT_EQ(static_cast<std::int16_t>(r[reg::dip]), -6235);
  EXPECT_EQ(r[reg::fit_residual_rms], 46);
  EXPECT_EQ(static_cast<std::int16_t>(r[reg::correction]), 3001);  // 30.004 - 359.996 wrapped = +30.008
  EXPECT_EQ(r[reg::tool_temperature], 0x8000);                     // the link carries no temperature
  EXPECT_EQ(r[9], 0);                                              // reserved registers read 0
  EXPECT_EQ(r[99], 0);
}

// The calibration's QC on the PLC: status bits 13 (temperature outside the
// calibrated range) and 14 (expired), and register 8, the tool's temperature.
TEST(PlcRegisterMap, CalibrationFlagsAndTheToolsTemperature) {
  Snapshot s = survey_frame();
  RegisterImage r = build(s, true);
  EXPECT_EQ(r[reg::status] & (status_bit::calibration_temperature | status_bit::calibration_expired), 0);
  EXPECT_EQ(r[reg::tool_temperature], 0x8000) << "no temperature on the link: the int16 sentinel";
  s.temperature_known = true;
  s.temperature_c = 151.236;
  s.calibration_out_of_range = true;
  r = build(s, true);
  EXPECT_EQ(r[reg::status] & status_bit::calibration_temperature, status_bit::calibration_temperature);
  EXPECT_EQ(r[reg::status] & status_bit::calibration_expired, 0);
  EXPECT_EQ(r[reg::tool_temperature], 15124);
  s.calibration_out_of_range = false;
  s.calibration_expired = true;
  s.temperature_c = -12.34;
  r = build(s, true);
  EXPECT_EQ(r[reg::status] & status_bit::calibration_expired, status_bit::calibration_expired);
  EXPECT_EQ(r[reg::status] & status_bit::calibration_temperature, 0);
  EXPECT_EQ(static_cast<std::int16_t>(r[reg::tool_temperature]), -1234);
  EXPECT_EQ(status_bit::calibration_temperature, 0x2000);
  EXPECT_EQ(status_bit::calibration_expired, 0x4000);
}

TEST(PlcRegisterMap, FloatsInBothWordOrders) {
  for (const WordOrder o : {WordOrder::big, WordOrder::little}) {
    PlcMapConfig cfg;
    cfg.word_order = o;
    const RegisterImage r = build(survey_frame(), true, cfg);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_inclination, o), 89.996f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_azimuth_raw_true, o), 359.5f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_azimuth_raw_grid, o), 5.25f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_azimuth_mag, o), 30.004f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_toolface, o), 123.456f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_total_field, o), 48765.0f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_dip, o), -62.345f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_sweep_coverage_pct, o), 75.0f);
    EXPECT_FLOAT_EQ(float_at(r, reg::f_data_age_ms, o), 250.0f);
  }
  // 30.004f = 0x41F00831: big puts 0x41F0 first, little 0x0831 first.
  PlcMapConfig little;
  little.word_order = WordOrder::little;
  EXPECT_EQ(build(survey_frame(), true)[reg::f_azimuth_mag], 0x41F0);
  EXPECT_EQ(build(survey_frame(), true, little)[reg::f_azimuth_mag], 0x0831);
}

TEST(PlcRegisterMap, NoFrameYetGivesSentinels) {
  const RegisterImage r = build(Snapshot{}, false);
  EXPECT_EQ(r[reg::status], 0);
  EXPECT_EQ(r[reg::heartbeat], 0);
  EXPECT_EQ(r[reg::data_age_ms], kSentinelU16);
  for (std::uint16_t a = reg::inclination; a <= reg::magnetic_toolface; ++a) EXPECT_EQ(r[a], kSentinelU16) << a;
  EXPECT_EQ(r[reg::total_gravity], kSentinelU16);
  EXPECT_EQ(r[reg::total_field], kSentinelU16);
  EXPECT_EQ(r[reg::dip], kSentinelS16);
  EXPECT_EQ(r[reg::fit_residual_rms], kSentinelU16);
  EXPECT_EQ(r[reg::correction], kSentinelS16);
  for (std::uint16_t a = reg::f_inclination; a < reg::f_sweep_coverage_pct; a += 2)
    EXPECT_TRUE(std::isnan(float_at(r, a, WordOrder::big))) << a;
  EXPECT_TRUE(std::isnan(float_at(r, reg::f_data_age_ms, WordOrder::big)));
}

TEST(PlcRegisterMap, AzimuthUndefinedNearVertical) {
  Snapshot s = survey_frame();
  s.azimuth_defined = false;
  s.toolface_magnetic = true;
  s.inclination_deg = 0.3;
  const RegisterImage r = build(s, true);
  EXPECT_TRUE(r[reg::status] & status_bit::azimuth_undefined);
  EXPECT_TRUE(r[reg::status] & status_bit::toolface_magnetic);
  EXPECT_TRUE(r[reg::status] & status_bit::data_valid);
  EXPECT_EQ(r[reg::inclination], 30);
  for (std::uint16_t a = reg::azimuth_raw_mag; a <= reg::azimuth_grid; ++a) EXPECT_EQ(r[a], kSentinelU16);
  EXPECT_EQ(r[reg::correction], kSentinelS16);
  EXPECT_EQ(r[reg::toolface_kind], 1);
  EXPECT_NE(r[reg::toolface], kSentinelU16);
  EXPECT_TRUE(std::isnan(float_at(r, reg::f_azimuth_mag, WordOrder::big)));
}

TEST(PlcRegisterMap, OldDataClearsDataValidButKeepsValues) {
  PlcMapConfig cfg;
  cfg.data_valid_ms = 200;
  const RegisterImage r = build(survey_frame(), false, cfg);  // 250 ms old
  EXPECT_FALSE(r[reg::status] & status_bit::data_valid);
  EXPECT_FALSE(r[reg::status] & status_bit::link_up);
  EXPECT_EQ(r[reg::data_age_ms], 250);
  EXPECT_EQ(r[reg::inclination], 9000);
}

TEST(PlcRegisterMap, RejectedFrameAndStaleFit) {
  Snapshot s = survey_frame();
  s.valid = false;
  s.fit_stale = true;
  const RegisterImage r = build(s, true);
  EXPECT_EQ(r[reg::status],
            status_bit::fit_stale | status_bit::link_up | status_bit::frame_received | status_bit::frame_rejected);
  EXPECT_EQ(r[reg::inclination], kSentinelU16);
  EXPECT_EQ(r[reg::toolface_kind], kSentinelU16);
}

TEST(PlcRegisterMap, CountersAndClamping) {
  PlcCounters c;
  c.clients = 3;
  c.refused = 65536 + 2;
  c.exceptions = 9;
  c.evicted = 4;
  c.deadline_closed = 65536 * 3 + 5;
  c.replaced = 6;
  Snapshot s = survey_frame();
  s.total_field = 1e9;
  s.dip_deg = -1000.0;
  const RegisterImage r = build(s, true, {}, c);
  EXPECT_EQ(r[reg::diag_clients], 3);
  EXPECT_EQ(r[reg::diag_refused], 2);
  EXPECT_EQ(r[reg::diag_exceptions], 9);
  EXPECT_EQ(r[reg::diag_evicted], 4);
  EXPECT_EQ(r[reg::diag_deadline_closed], 5);
  EXPECT_EQ(r[reg::diag_replaced], 6);
  EXPECT_EQ(r[reg::total_field], 65534);  // clamped below the sentinel
  EXPECT_EQ(static_cast<std::int16_t>(r[reg::dip]), -32767);
}

TEST(PlcRegisterMap, AngleScaling) {
  EXPECT_EQ(angle_x100(0.0), 0);
  EXPECT_EQ(angle_x100(359.99), 35999);
  EXPECT_EQ(angle_x100(360.0), 0);
  EXPECT_EQ(angle_x100(-90.0), 27000);
  EXPECT_EQ(angle_x100(NAN), kSentinelU16);
  EXPECT_EQ(signed_scaled(-1.234, 100.0), static_cast<std::uint16_t>(-123));
}

TEST(PlcRegisterMap, VectorModelAndQcBits) {
  Snapshot s = survey_frame();
  RegisterImage r = build(s, true);
  EXPECT_EQ(r[reg::status] & (status_bit::qc_gravity_fail | status_bit::qc_field_fail | status_bit::qc_dip_fail |
                              status_bit::vector_model),
            0);
  EXPECT_EQ(r[reg::azimuth_vector_mag], kSentinelU16);  // no vector model: unavailable
  EXPECT_TRUE(std::isnan(float_at(r, reg::f_azimuth_vector_mag, WordOrder::big)));

  s.has_vector = true;
  s.azimuth_vector_deg = 31.25;
  s.azimuth_vector_true_deg = 34.75;
  s.azimuth_vector_grid_deg = -1.0;
  s.qc_field_fail = true;
  s.qc_dip_fail = true;
  s.station_surveys = 65538;
  r = build(s, true);
  EXPECT_TRUE(r[reg::status] & status_bit::vector_model);
  EXPECT_TRUE(r[reg::status] & status_bit::qc_field_fail);
  EXPECT_TRUE(r[reg::status] & status_bit::qc_dip_fail);
  EXPECT_FALSE(r[reg::status] & status_bit::qc_gravity_fail);
  EXPECT_EQ(r[reg::azimuth_vector_mag], 3125);
  EXPECT_EQ(r[reg::azimuth_vector_true], 3475);
  EXPECT_EQ(r[reg::azimuth_vector_grid], 35900);
  EXPECT_EQ(r[reg::station_surveys], 2);
  EXPECT_FLOAT_EQ(float_at(r, reg::f_azimuth_vector_true, WordOrder::big), 34.75f);

  // A rejected frame carries no QC verdict.
  s.valid = false;
  r = build(s, true);
  EXPECT_FALSE(r[reg::status] & status_bit::qc_field_fail);
}

}  // namespace
}  // namespace mwd::daemon::plc
