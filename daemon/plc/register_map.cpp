#include "daemon/plc/register_map.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace mwd::daemon::plc {

std::uint16_t angle_x100(double deg) noexcept {
  if (!std::isfinite(deg)) return kSentinelU16;
  long v = std::lround(std::fmod(deg, 360.0) * 100.0) % 36000;  // 359.999 rounds to 36000 -> 0
  if (v < 0) v += 36000;
  return static_cast<std::uint16_t>(v);
}

std::uint16_t unsigned_scaled(double v, double scale) noexcept {
  if (!std::isfinite(v)) return kSentinelU16;
  const double s = std::round(v * scale);
  if (s <= 0.0) return 0;
  if (s >= 65534.0) return 65534;
  return static_cast<std::uint16_t>(s);
}

std::uint16_t signed_scaled(double v, double scale) noexcept {
  if (!std::isfinite(v)) return kSentinelS16;
  double s = std::round(v * scale);
  if (s < -32767.0) s = -32767.0;
  if (s > 32767.0) s = 32767.0;
  return static_cast<std::uint16_t>(static_cast<std::int16_t>(s));
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap180(double deg) noexcept { return std::remainder(deg, 360.0); }

void put_float(RegisterImage& r, std::uint16_t at, double v, WordOrder order) noexcept {
  const std::uint32_t bits = std::isfinite(v) ? std::bit_cast<std::uint32_t>(static_cast<float>(v)) : kSentinelF32;
  const auto hi = static_cast<std::uint16_t>(bits >> 16), lo = static_cast<std::uint16_t>(bits & 0xFFFFu);
  r[at] = order == WordOrder::big ? hi : lo;
  r[at + 1u] = order == WordOrder::big ? lo : hi;
}

std::uint16_t low16(std::uint64_t v) noexcept { return static_cast<std::uint16_t>(v & 0xFFFFu); }

}  // namespace

void build_register_image(const ImageInputs& in, const PlcMapConfig& config, RegisterImage& r) noexcept {
  const Snapshot& s = in.snapshot;
  r.fill(0);
  const bool have_frame = s.frames > 0;
  const bool survey = have_frame && s.valid;
  const std::int64_t age_ns = in.now_mono_ns - s.mono_ns;
  const double age_ms = have_frame ? static_cast<double>(age_ns < 0 ? 0 : age_ns) / 1e6 : kNaN;
  const bool fresh = have_frame && age_ns <= config.data_valid_ms * 1'000'000;
  const bool azimuth = survey && s.azimuth_defined;

  std::uint16_t st = 0;
  if (survey && fresh) st |= status_bit::data_valid;
  if (s.has_fit && !s.fit_stale) st |= status_bit::fit_valid;
  if (s.has_fit && s.fit_stale) st |= status_bit::fit_stale;
  if (in.link_up) st |= status_bit::link_up;
  if (config.replay) st |= status_bit::replay;
  if (survey && !s.azimuth_defined) st |= status_bit::azimuth_undefined;
  if (survey && s.toolface_magnetic) st |= status_bit::toolface_magnetic;
  if (have_frame) st |= status_bit::frame_received;
  if (have_frame && !s.valid) st |= status_bit::frame_rejected;
  if (survey && s.qc_gravity_fail) st |= status_bit::qc_gravity_fail;
  if (survey && s.qc_field_fail) st |= status_bit::qc_field_fail;
  if (survey && s.qc_dip_fail) st |= status_bit::qc_dip_fail;
  if (s.has_vector) st |= status_bit::vector_model;
  if (have_frame && s.calibration_out_of_range) st |= status_bit::calibration_temperature;
  if (have_frame && s.calibration_expired) st |= status_bit::calibration_expired;
  r[reg::status] = st;
  r[reg::heartbeat] = low16(s.frames);
  r[reg::data_age_ms] = unsigned_scaled(age_ms, 1.0);
  r[reg::map_version] = kMapVersion;
  r[reg::fit_id] = s.has_fit ? low16(s.fit_id) : 0;
  const double coverage = s.sectors > 0 ? 100.0 * s.sectors_filled / s.sectors : 0.0;
  r[reg::sweep_coverage_pct] = unsigned_scaled(coverage, 1.0);
  r[reg::sectors_filled] = static_cast<std::uint16_t>(s.sectors_filled < 0 ? 0 : s.sectors_filled);
  r[reg::sectors] = static_cast<std::uint16_t>(s.sectors < 0 ? 0 : s.sectors);

  // Unavailable values become NaN here, and so the sentinels below.
  const auto when = [](bool ok, double v) { return ok ? v : kNaN; };
  const double inc = when(survey, s.inclination_deg);
  const double azi_raw[3] = {when(azimuth, s.azimuth_raw_deg), when(azimuth, s.azimuth_raw_true_deg),
                             when(azimuth, s.azimuth_raw_grid_deg)};
  const double azi[3] = {when(azimuth, s.azimuth_deg), when(azimuth, s.azimuth_true_deg),
                         when(azimuth, s.azimuth_grid_deg)};
  const bool vector = azimuth && s.has_vector;
  const double azi_vec[3] = {when(vector, s.azimuth_vector_deg), when(vector, s.azimuth_vector_true_deg),
                             when(vector, s.azimuth_vector_grid_deg)};
  const double tf = when(survey, s.toolface_deg), gtf = when(survey, s.gravity_toolface_deg),
               mtf = when(survey, s.magnetic_toolface_deg);
  const double g = when(survey, s.total_gravity), b = when(survey, s.total_field), dip = when(survey, s.dip_deg);
  const double rms = when(s.has_fit, s.fit_residual_rms_deg);
  const double delta = when(azimuth, wrap180(s.azimuth_deg - s.azimuth_raw_deg));

  r[reg::inclination] = unsigned_scaled(inc, 100.0);
  r[reg::azimuth_raw_mag] = angle_x100(azi_raw[0]);
  r[reg::azimuth_raw_true] = angle_x100(azi_raw[1]);
  r[reg::azimuth_raw_grid] = angle_x100(azi_raw[2]);
  r[reg::azimuth_mag] = angle_x100(azi[0]);
  r[reg::azimuth_true] = angle_x100(azi[1]);
  r[reg::azimuth_grid] = angle_x100(azi[2]);
  r[reg::toolface] = angle_x100(tf);
  r[reg::toolface_kind] = survey ? (s.toolface_magnetic ? 1 : 0) : kSentinelU16;
  r[reg::gravity_toolface] = angle_x100(gtf);
  r[reg::magnetic_toolface] = angle_x100(mtf);
  r[reg::total_gravity] = unsigned_scaled(g, 10000.0);
  r[reg::total_field] = unsigned_scaled(b, 0.1);
  r[reg::dip] = signed_scaled(dip, 100.0);
  r[reg::fit_residual_rms] = unsigned_scaled(rms, 1000.0);
  r[reg::correction] = signed_scaled(delta, 100.0);
  r[reg::azimuth_vector_mag] = angle_x100(azi_vec[0]);
  r[reg::azimuth_vector_true] = angle_x100(azi_vec[1]);
  r[reg::azimuth_vector_grid] = angle_x100(azi_vec[2]);
  r[reg::station_surveys] = low16(s.station_surveys);
  r[reg::tool_temperature] = signed_scaled(when(have_frame && s.temperature_known, s.temperature_c), 100.0);

  const PlcCounters& c = in.counters;
  r[reg::diag_clients] = low16(c.clients);
  r[reg::diag_refused] = low16(c.refused);
  r[reg::diag_slow_readers] = low16(c.slow_readers_dropped);
  r[reg::diag_idle_closed] = low16(c.idle_closed);
  r[reg::diag_bad_frames] = low16(c.bad_frames);
  r[reg::diag_exceptions] = low16(c.exceptions);
  r[reg::diag_rtu_crc_errors] = low16(c.rtu_crc_errors);
  r[reg::diag_evicted] = low16(c.evicted);
  r[reg::diag_deadline_closed] = low16(c.deadline_closed);
  r[reg::diag_replaced] = low16(c.replaced);

  const WordOrder o = config.word_order;
  const auto norm360 = [](double v) { return std::isfinite(v) ? v - 360.0 * std::floor(v / 360.0) : v; };
  put_float(r, reg::f_inclination, inc, o);
  put_float(r, reg::f_azimuth_raw_mag, norm360(azi_raw[0]), o);
  put_float(r, reg::f_azimuth_raw_true, norm360(azi_raw[1]), o);
  put_float(r, reg::f_azimuth_raw_grid, norm360(azi_raw[2]), o);
  put_float(r, reg::f_azimuth_mag, norm360(azi[0]), o);
  put_float(r, reg::f_azimuth_true, norm360(azi[1]), o);
  put_float(r, reg::f_azimuth_grid, norm360(azi[2]), o);
  put_float(r, reg::f_toolface, norm360(tf), o);
  put_float(r, reg::f_gravity_toolface, norm360(gtf), o);
  put_float(r, reg::f_magnetic_toolface, norm360(mtf), o);
  put_float(r, reg::f_total_gravity, g, o);
  put_float(r, reg::f_total_field, b, o);
  put_float(r, reg::f_dip, dip, o);
  put_float(r, reg::f_fit_residual_rms, rms, o);
  put_float(r, reg::f_sweep_coverage_pct, coverage, o);
  put_float(r, reg::f_correction, delta, o);
  put_float(r, reg::f_data_age_ms, age_ms, o);
  put_float(r, reg::f_azimuth_vector_mag, norm360(azi_vec[0]), o);
  put_float(r, reg::f_azimuth_vector_true, norm360(azi_vec[1]), o);
  put_float(r, reg::f_azimuth_vector_grid, norm360(azi_vec[2]), o);
}

}  // namespace mwd::daemon::plc
