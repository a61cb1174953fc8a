// The PLC register map: the latest survey as Modbus registers, built from ONE
// snapshot per request so that a float pair or a block never mixes frames.
// FC03 (holding) and FC04 (input) serve the same map; docs/plc-registers.md
// is the reference for every address, scale and sentinel.
#pragma once

#include <array>
#include <cstdint>

#include "daemon/base/snapshot.hpp"
#include "daemon/plc/plc_config.hpp"
#include "daemon/plc/plc_counters.hpp"

namespace mwd::daemon::plc {

namespace reg {
// Status and timing (uint16).
inline constexpr std::uint16_t status = 0;
inline constexpr std::uint16_t heartbeat = 1;  // frames processed, mod 65536 (one step per frame)
inline constexpr std::uint16_t data_age_ms = 2;
inline constexpr std::uint16_t map_version = 3;
inline constexpr std::uint16_t fit_id = 4;  // low 16 bits; 0 = no fit
inline constexpr std::uint16_t sweep_coverage_pct = 5;
inline constexpr std::uint16_t sectors_filled = 6;
inline constexpr std::uint16_t sectors = 7;
inline constexpr std::uint16_t tool_temperature = 8;  // int16, degC x100 (sentinel: the link carries none)
// Scaled integers.
inline constexpr std::uint16_t inclination = 10;      // uint16, deg x100
inline constexpr std::uint16_t azimuth_raw_mag = 11;  // uint16, deg x100, 0..35999
inline constexpr std::uint16_t azimuth_raw_true = 12;
inline constexpr std::uint16_t azimuth_raw_grid = 13;
inline constexpr std::uint16_t azimuth_mag = 14;  // compensated
inline constexpr std::uint16_t azimuth_true = 15;
inline constexpr std::uint16_t azimuth_grid = 16;
inline constexpr std::uint16_t toolface = 17;
inline constexpr std::uint16_t toolface_kind = 18;  // 0 gravity, 1 magnetic
inline constexpr std::uint16_t gravity_toolface = 19;
inline constexpr std::uint16_t magnetic_toolface = 20;
inline constexpr std::uint16_t total_gravity = 21;       // uint16, g x10000
inline constexpr std::uint16_t total_field = 22;         // uint16, nT / 10
inline constexpr std::uint16_t dip = 23;                 // int16, deg x100
inline constexpr std::uint16_t fit_residual_rms = 24;    // uint16, deg x1000
inline constexpr std::uint16_t correction = 25;          // int16, deg x100 (compensated - raw)
inline constexpr std::uint16_t azimuth_vector_mag = 26;  // uint16, deg x100: vector model (h - b)
inline constexpr std::uint16_t azimuth_vector_true = 27;
inline constexpr std::uint16_t azimuth_vector_grid = 28;
inline constexpr std::uint16_t station_surveys = 29;  // station surveys taken, mod 65536
// Server diagnostics (uint16, mod 65536).
inline constexpr std::uint16_t diag_clients = 30;
inline constexpr std::uint16_t diag_refused = 31;
inline constexpr std::uint16_t diag_slow_readers = 32;
inline constexpr std::uint16_t diag_idle_closed = 33;
inline constexpr std::uint16_t diag_bad_frames = 34;
inline constexpr std::uint16_t diag_exceptions = 35;
inline constexpr std::uint16_t diag_rtu_crc_errors = 36;
inline constexpr std::uint16_t diag_evicted = 37;          // max_clients reached: a connection made room
inline constexpr std::uint16_t diag_deadline_closed = 38;  // first_request_timeout_s / request_timeout_s
inline constexpr std::uint16_t diag_replaced = 39;         // max_per_source reached: the address's oldest closed
// float32 copies, two registers each, in the configured word order.
inline constexpr std::uint16_t f_inclination = 100;
inline constexpr std::uint16_t f_azimuth_raw_mag = 102;
inline constexpr std::uint16_t f_azimuth_raw_true = 104;
inline constexpr std::uint16_t f_azimuth_raw_grid = 106;
inline constexpr std::uint16_t f_azimuth_mag = 108;
inline constexpr std::uint16_t f_azimuth_true = 110;
inline constexpr std::uint16_t f_azimuth_grid = 112;
inline constexpr std::uint16_t f_toolface = 114;
inline constexpr std::uint16_t f_gravity_toolface = 116;
inline constexpr std::uint16_t f_magnetic_toolface = 118;
inline constexpr std::uint16_t f_total_gravity = 120;
inline constexpr std::uint16_t f_total_field = 122;
inline constexpr std::uint16_t f_dip = 124;
inline constexpr std::uint16_t f_fit_residual_rms = 126;
inline constexpr std::uint16_t f_sweep_coverage_pct = 128;
inline constexpr std::uint16_t f_correction = 130;
inline constexpr std::uint16_t f_data_age_ms = 132;
inline constexpr std::uint16_t f_azimuth_vector_mag = 134;
inline constexpr std::uint16_t f_azimuth_vector_true = 136;
inline constexpr std::uint16_t f_azimuth_vector_grid = 138;
inline constexpr std::uint16_t count = 140;  // addresses 0..139; unlisted ones read 0
}  // namespace reg

inline constexpr std::uint16_t kMapVersion = 1;

// Status bits (register 0).
namespace status_bit {
inline constexpr std::uint16_t data_valid = 1u << 0;  // a valid survey younger than data_valid_ms
inline constexpr std::uint16_t fit_valid = 1u << 1;   // a fit is applied and not stale
inline constexpr std::uint16_t fit_stale = 1u << 2;
inline constexpr std::uint16_t link_up = 1u << 3;
inline constexpr std::uint16_t azimuth_undefined = 1u << 4;
inline constexpr std::uint16_t toolface_magnetic = 1u << 5;
inline constexpr std::uint16_t frame_received = 1u << 6;            // at least one frame since start
inline constexpr std::uint16_t frame_rejected = 1u << 7;            // the latest frame was rejected
inline constexpr std::uint16_t qc_gravity_fail = 1u << 8;           // |g| off 1 g by more than the QC limit
inline constexpr std::uint16_t qc_field_fail = 1u << 9;             // |B| off the reference field
inline constexpr std::uint16_t qc_dip_fail = 1u << 10;              // dip off the reference dip
inline constexpr std::uint16_t vector_model = 1u << 11;             // a vector model is in force (registers 26-28)
inline constexpr std::uint16_t replay = 1u << 12;                   // the data is a replayed recording, not live
inline constexpr std::uint16_t calibration_temperature = 1u << 13;  // the tool is outside the calibrated range
inline constexpr std::uint16_t calibration_expired = 1u << 14;      // past the calibration's valid-until day
}  // namespace status_bit

inline constexpr std::uint16_t kSentinelU16 = 0xFFFF;      // unsigned value unavailable
inline constexpr std::uint16_t kSentinelS16 = 0x8000;      // signed value unavailable (-32768)
inline constexpr std::uint32_t kSentinelF32 = 0x7FC00000;  // float unavailable (quiet NaN)

using RegisterImage = std::array<std::uint16_t, reg::count>;

struct ImageInputs {
  const Snapshot& snapshot;
  bool link_up;
  std::int64_t now_mono_ns;
  const PlcCounters& counters;
};

void build_register_image(const ImageInputs& in, const PlcMapConfig& config, RegisterImage& out) noexcept;

// Scalings, exposed for the tests and the documentation's examples.
std::uint16_t angle_x100(double deg) noexcept;                   // wrapped into 0..35999; NaN: sentinel
std::uint16_t unsigned_scaled(double v, double scale) noexcept;  // clamped 0..65534; NaN: sentinel
std::uint16_t signed_scaled(double v, double scale) noexcept;    // clamped -32767..32767; NaN: sentinel

}  // namespace mwd::daemon::plc
