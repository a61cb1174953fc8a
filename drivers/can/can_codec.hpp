// Encoding and decoding of the tool link's CAN messages (docs/wire-can.md):
// SYNC, NMT, heartbeat, EMCY, TPDO1 (Gx Gy Gz + counter), TPDO2 (Hx Hy Hz +
// counter), each with one byte of the temperature when it is on, and, with
// CAN FD, one frame with all six. Pure code: no sockets,
// no clocks, no allocation; decode() never throws and reports a status.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/can/can_config.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::drivers::can {

// CANopen NMT states as carried in the heartbeat's one byte.
enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};
const char* to_string(NmtState s) noexcept;

// CANopen NMT command specifiers (first byte of an NMT frame).
enum class NmtCommand : std::uint8_t {
  start = 0x01,
  stop = 0x02,
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};

constexpr std::uint8_t kTpduLength = 7;             // three int16 LE + 8-bit counter
constexpr std::uint8_t kTpduTemperatureLength = 8;  // + one byte of the temperature (can.temperature)
constexpr std::uint8_t kFdSampleLength = 16;        // six int16 LE + counter + 3 reserved (FD length 16)

enum class MessageKind : std::uint8_t { gravity_half, field_half, full_sample, heartbeat, emcy, sync, nmt, unknown };
const char* to_string(MessageKind k) noexcept;

enum class DecodeStatus : std::uint8_t {
  ok,
  unknown_id,    // not an identifier this link uses
  wrong_length,  // right identifier, wrong payload length
  remote_frame,  // RTR frames carry no data
  extended_id,   // 29-bit identifier; the link uses 11-bit ones
  bad_value,     // e.g. a heartbeat state byte that is no NMT state
  wrong_format,  // classic frame where FD is configured, or the reverse
};
const char* to_string(DecodeStatus s) noexcept;

struct DecodedMessage {
  DecodeStatus status = DecodeStatus::unknown_id;
  MessageKind kind = MessageKind::unknown;
  std::array<std::int16_t, 3> g{};  // gravity_half / full_sample (scaled)
  std::array<std::int16_t, 3> h{};  // field_half / full_sample (scaled)
  std::uint8_t counter = 0;
  // can.temperature: the TPDO's 8th byte (gravity half: the temperature's
  // low byte, field half: its high byte), or the FD frame's whole value.
  std::uint8_t temperature_byte = 0;
  std::int16_t temperature = kNoTemperature;   // full_sample
  NmtState nmt_state = NmtState::boot_up;      // heartbeat
  std::uint16_t emcy_code = 0;                 // emcy
  std::uint8_t emcy_register = 0;              // emcy
  NmtCommand nmt_command = NmtCommand::start;  // nmt (the tool's side)
  std::uint8_t nmt_node = 0;                   // nmt: 0 = all nodes
};

class CanCodec {
 public:
  explicit CanCodec(const CanLinkConfig& config) noexcept;

  // The daemon's side: what the tool sends.
  DecodedMessage decode_from_tool(const CanFrame& frame) const noexcept;
  // The tool's side: what the daemon sends (SYNC, NMT).
  DecodedMessage decode_from_master(const CanFrame& frame) const noexcept;

  CanFrame sync() const noexcept;
  CanFrame nmt(NmtCommand command, std::uint8_t node) const noexcept;
  CanFrame heartbeat(NmtState state) const noexcept;
  CanFrame emcy(std::uint16_t code, std::uint8_t error_register) const noexcept;
  // temperature (0.01 degC) is sent only when can.temperature is on.
  CanFrame tpdo1(const std::array<std::int16_t, 3>& g, std::uint8_t counter,
                 std::int16_t temperature = kNoTemperature) const noexcept;
  CanFrame tpdo2(const std::array<std::int16_t, 3>& h, std::uint8_t counter,
                 std::int16_t temperature = kNoTemperature) const noexcept;
  CanFrame fd_sample(const std::array<std::int16_t, 3>& g, const std::array<std::int16_t, 3>& h, std::uint8_t counter,
                     std::int16_t temperature = kNoTemperature) const noexcept;
  bool temperature() const noexcept { return temperature_; }

  std::uint8_t node() const noexcept { return node_; }

 private:
  std::uint32_t sync_id_, nmt_id_, tpdo1_id_, tpdo2_id_, heartbeat_id_, emcy_id_;
  std::uint8_t node_;
  bool fd_;
  bool temperature_;
  double g_scale_, h_scale_;
};

}  // namespace mwd::drivers::can
