// Settings of the SocketCAN tool link. Defaults follow CANopen's predefined
// connection set (SYNC 0x080, TPDO1 0x180+node, TPDO2 0x280+node, heartbeat
// 0x700+node, EMCY 0x080+node, NMT 0x000); every one can be overridden for a
// tool that uses other identifiers. validate() names the key as the daemon's
// TOML does ("can.node_id", ...).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace mwd::drivers::can {

struct CanLinkConfig {
  std::string interface = "can0";             // can.interface
  int node_id = 5;                            // can.node_id, 1..127
  std::uint32_t sync_id = 0x080;              // can.sync_id
  std::uint32_t nmt_id = 0x000;               // can.nmt_id
  std::optional<std::uint32_t> tpdo1_id;      // can.tpdo1_id (Gx Gy Gz counter); default 0x180 + node
  std::optional<std::uint32_t> tpdo2_id;      // can.tpdo2_id (Hx Hy Hz counter); default 0x280 + node
  std::optional<std::uint32_t> heartbeat_id;  // can.heartbeat_id; default 0x700 + node
  std::optional<std::uint32_t> emcy_id;       // can.emcy_id; default 0x080 + node
  double poll_rate_hz = 10.0;                 // can.poll_rate_hz: SYNCs per second
  int pair_timeout_ms = 50;                   // can.pair_timeout_ms: max wait for a TPDO's partner
  int heartbeat_timeout_ms = 3000;            // can.heartbeat_timeout_ms: silence that marks the tool offline
  bool send_nmt_start = true;                 // can.send_nmt_start: start a pre-operational tool
  bool fd = false;                            // can.fd: one CAN FD frame carries all six values
  // can.temperature: the tool's temperature, int16 in 0.01 degC, rides in the
  // 8th byte of each TPDO (TPDO1 the low byte, TPDO2 the high byte; 8-byte
  // TPDOs), or in bytes 13-14 of the FD frame. Off: 7-byte TPDOs, as before.
  bool temperature = false;
  bool bus_error_frames = false;  // can.bus_error_frames: also report the (flooding) bus-error class
  // can.g_scale / can.h_scale: multiplier from the tool's counts to the
  // counts the daemon's calibration expects (1 = as sent). Saturates at int16.
  double g_scale = 1.0;
  double h_scale = 1.0;

  std::uint32_t tpdo1() const noexcept { return tpdo1_id.value_or(0x180u + static_cast<std::uint32_t>(node_id)); }
  std::uint32_t tpdo2() const noexcept { return tpdo2_id.value_or(0x280u + static_cast<std::uint32_t>(node_id)); }
  std::uint32_t heartbeat() const noexcept {
    return heartbeat_id.value_or(0x700u + static_cast<std::uint32_t>(node_id));
  }
  std::uint32_t emcy() const noexcept { return emcy_id.value_or(0x080u + static_cast<std::uint32_t>(node_id)); }

  // Throws std::invalid_argument naming the key, e.g. "can.node_id must be 1..127, got 0".
  void validate() const;
};

}  // namespace mwd::drivers::can
