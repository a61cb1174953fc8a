#include "drivers/can/can_codec.hpp"

#include <cmath>
#include <limits>

namespace mwd::drivers::can {
namespace {

void put_i16(CanFrame& f, std::size_t at, std::int16_t v) noexcept {
  const auto u = static_cast<std::uint16_t>(v);
  f.data[at] = static_cast<std::uint8_t>(u & 0xFFu);
  f.data[at + 1] = static_cast<std::uint8_t>(u >> 8);
}

std::int16_t get_i16(const CanFrame& f, std::size_t at) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(f.data[at] | (f.data[at + 1] << 8)));
}

std::int16_t scaled(std::int16_t v, double scale) noexcept {
  if (scale == 1.0) return v;
  const double s = std::round(static_cast<double>(v) * scale);
  constexpr double lo = std::numeric_limits<std::int16_t>::min();
  constexpr double hi = std::numeric_limits<std::int16_t>::max();
  return static_cast<std::int16_t>(s < lo ? lo : (s > hi ? hi : s));
}

std::array<std::int16_t, 3> triple(const CanFrame& f, std::size_t at, double scale) noexcept {
  return {scaled(get_i16(f, at), scale), scaled(get_i16(f, at + 2), scale), scaled(get_i16(f, at + 4), scale)};
}

CanFrame frame(std::uint32_t id, std::uint8_t len) noexcept {
  CanFrame f;
  f.id = id;
  f.len = len;
  return f;
}

bool is_nmt_state(std::uint8_t b) noexcept { return b == 0x00 || b == 0x04 || b == 0x05 || b == 0x7F; }

bool is_nmt_command(std::uint8_t b) noexcept { return b == 0x01 || b == 0x02 || b == 0x80 || b == 0x81 || b == 0x82; }

DecodedMessage with(DecodeStatus s, MessageKind k) noexcept {
  DecodedMessage m;
  m.status = s;
  m.kind = k;
  return m;
}

}  // namespace

const char* to_string(NmtState s) noexcept {
  switch (s) {
    case NmtState::boot_up: return "boot-up";
    case NmtState::stopped: return "stopped";
    case NmtState::operational: return "operational";
    case NmtState::pre_operational: return "pre-operational";
  }
  return "unknown";
}

const char* to_string(MessageKind k) noexcept {
  switch (k) {
    case MessageKind::gravity_half: return "tpdo1";
    case MessageKind::field_half: return "tpdo2";
    case MessageKind::full_sample: return "fd-sample";
    case MessageKind::heartbeat: return "heartbeat";
    case MessageKind::emcy: return "emcy";
    case MessageKind::sync: return "sync";
    case MessageKind::nmt: return "nmt";
    case MessageKind::unknown: return "unknown";
  }
  return "unknown";
}

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::unknown_id: return "unknown identifier";
    case DecodeStatus::wrong_length: return "wrong length";
    case DecodeStatus::remote_frame: return "remote frame";
    case DecodeStatus::extended_id: return "extended identifier";
    case DecodeStatus::bad_value: return "bad value";
    case DecodeStatus::wrong_format: return "classic/FD format mismatch";
  }
  return "unknown";
}

CanCodec::CanCodec(const CanLinkConfig& c) noexcept
    : sync_id_(c.sync_id),
      nmt_id_(c.nmt_id),
      tpdo1_id_(c.tpdo1()),
      tpdo2_id_(c.tpdo2()),
      heartbeat_id_(c.heartbeat()),
      emcy_id_(c.emcy()),
      node_(static_cast<std::uint8_t>(c.node_id)),
      fd_(c.fd),
      temperature_(c.temperature),
      g_scale_(c.g_scale),
      h_scale_(c.h_scale) {}

DecodedMessage CanCodec::decode_from_tool(const CanFrame& f) const noexcept {
  if (f.extended) return with(DecodeStatus::extended_id, MessageKind::unknown);
  if (f.len > f.data.size()) return with(DecodeStatus::wrong_length, MessageKind::unknown);
  MessageKind kind = MessageKind::unknown;
  if (f.id == tpdo1_id_)
    kind = fd_ ? MessageKind::full_sample : MessageKind::gravity_half;
  else if (f.id == tpdo2_id_ && !fd_)
    kind = MessageKind::field_half;
  else if (f.id == heartbeat_id_)
    kind = MessageKind::heartbeat;
  else if (f.id == emcy_id_)
    kind = MessageKind::emcy;
  else
    return with(DecodeStatus::unknown_id, MessageKind::unknown);
  if (f.remote) return with(DecodeStatus::remote_frame, kind);

  DecodedMessage m = with(DecodeStatus::ok, kind);
  switch (kind) {
    case MessageKind::gravity_half:
    case MessageKind::field_half:
      if (f.fd) return with(DecodeStatus::wrong_format, kind);
      if (f.len != (temperature_ ? kTpduTemperatureLength : kTpduLength)) return with(DecodeStatus::wrong_length, kind);
      if (kind == MessageKind::gravity_half)
        m.g = triple(f, 0, g_scale_);
      else
        m.h = triple(f, 0, h_scale_);
      m.counter = f.data[6];
      if (temperature_) m.temperature_byte = f.data[7];
      return m;
    case MessageKind::full_sample:
      if (!f.fd) return with(DecodeStatus::wrong_format, kind);
      if (f.len != kFdSampleLength) return with(DecodeStatus::wrong_length, kind);
      m.g = triple(f, 0, g_scale_);
      m.h = triple(f, 6, h_scale_);
      m.counter = f.data[12];
      if (temperature_) m.temperature = get_i16(f, 13);
      return m;
    case MessageKind::heartbeat:
      if (f.len != 1) return with(DecodeStatus::wrong_length, kind);
      // Only the four NMT states are valid heartbeat bytes; anything else is a bad frame.
      if (!is_nmt_state(f.data[0])) return with(DecodeStatus::bad_value, kind);
      m.nmt_state = static_cast<NmtState>(f.data[0]);
      return m;
    case MessageKind::emcy:
      if (f.len != 8) return with(DecodeStatus::wrong_length, kind);
      m.emcy_code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      m.emcy_register = f.data[2];
      return m;
    default: return with(DecodeStatus::unknown_id, MessageKind::unknown);
  }
}

DecodedMessage CanCodec::decode_from_master(const CanFrame& f) const noexcept {
  if (f.extended) return with(DecodeStatus::extended_id, MessageKind::unknown);
  if (f.len > f.data.size()) return with(DecodeStatus::wrong_length, MessageKind::unknown);
  MessageKind kind = MessageKind::unknown;
  if (f.id == sync_id_)
    kind = MessageKind::sync;
  else if (f.id == nmt_id_)
    kind = MessageKind::nmt;
  else
    return with(DecodeStatus::unknown_id, kind);
  if (f.remote) return with(DecodeStatus::remote_frame, kind);
  DecodedMessage m = with(DecodeStatus::ok, kind);
  if (kind == MessageKind::sync) {
    // CANopen allows an optional one-byte SYNC counter; it is accepted and ignored.
    if (f.len > 1) return with(DecodeStatus::wrong_length, kind);
    return m;
  }
  if (f.len != 2) return with(DecodeStatus::wrong_length, kind);
  if (!is_nmt_command(f.data[0])) return with(DecodeStatus::bad_value, kind);
  m.nmt_command = static_cast<NmtCommand>(f.data[0]);
  m.nmt_node = f.data[1];
  return m;
}

CanFrame CanCodec::sync() const noexcept { return frame(sync_id_, 0); }

CanFrame CanCodec::nmt(NmtCommand command, std::uint8_t node) const noexcept {
  CanFrame f = frame(nmt_id_, 2);
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

CanFrame CanCodec::heartbeat(NmtState state) const noexcept {
  CanFrame f = frame(heartbeat_id_, 1);
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

CanFrame CanCodec::emcy(std::uint16_t code, std::uint8_t error_register) const noexcept {
  CanFrame f = frame(emcy_id_, 8);
  f.data[0] = static_cast<std::uint8_t>(code & 0xFFu);
  f.data[1] = static_cast<std::uint8_t>(code >> 8);
  f.data[2] = error_register;
  return f;
}

CanFrame CanCodec::tpdo1(const std::array<std::int16_t, 3>& g, std::uint8_t counter,
                         std::int16_t temperature) const noexcept {
  CanFrame f = frame(tpdo1_id_, temperature_ ? kTpduTemperatureLength : kTpduLength);
  for (std::size_t i = 0; i < 3; ++i) put_i16(f, 2 * i, g[i]);
  f.data[6] = counter;
  if (temperature_) f.data[7] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(temperature) & 0xFFu);
  return f;
}

CanFrame CanCodec::tpdo2(const std::array<std::int16_t, 3>& h, std::uint8_t counter,
                         std::int16_t temperature) const noexcept {
  CanFrame f = frame(tpdo2_id_, temperature_ ? kTpduTemperatureLength : kTpduLength);
  for (std::size_t i = 0; i < 3; ++i) put_i16(f, 2 * i, h[i]);
  f.data[6] = counter;
  if (temperature_) f.data[7] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(temperature) >> 8);
  return f;
}

CanFrame CanCodec::fd_sample(const std::array<std::int16_t, 3>& g, const std::array<std::int16_t, 3>& h,
                             std::uint8_t counter, std::int16_t temperature) const noexcept {
  CanFrame f = frame(tpdo1_id_, kFdSampleLength);
  f.fd = true;
  for (std::size_t i = 0; i < 3; ++i) {
    put_i16(f, 2 * i, g[i]);
    put_i16(f, 6 + 2 * i, h[i]);
  }
  f.data[12] = counter;
  if (temperature_) put_i16(f, 13, temperature);
  return f;
}

}  // namespace mwd::drivers::can
