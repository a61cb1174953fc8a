#include "daemon/plc/rtu_framer.hpp"

namespace mwd::daemon::plc {

int rtu_request_length(std::span<const std::uint8_t> h) noexcept {
  if (h.size() < 2) return 0;
  switch (h[1]) {
    case 0x01: case 0x02: case 0x03: case 0x04: case 0x05: case 0x06: return 8;
    case 0x07: case 0x0B: case 0x0C: case 0x11: return 4;
    case 0x16: return 10;
    case 0x0F: case 0x10: return h.size() < 7 ? 0 : 9 + h[6];
    case 0x17: return h.size() < 11 ? 0 : 13 + h[10];
    case 0x14: case 0x15: return h.size() < 3 ? 0 : 5 + h[2];
    default: return -1;
  }
}

namespace {
bool crc_ok(const std::uint8_t* p, std::size_t n) noexcept {
  if (n < 4) return false;
  const std::uint16_t crc = crc16({p, n - 2});
  return p[n - 2] == (crc & 0xFF) && p[n - 1] == (crc >> 8);
}
}  // namespace

RtuFramer::Result RtuFramer::push(std::span<const std::uint8_t> in, std::int64_t now_ns) noexcept {
  Result r;
  if (frame_pending_) {  // the previous event's bytes are done with
    used_ = 0;
    frame_len_ = 0;
    frame_pending_ = false;
  }
  if (in.empty()) return r;
  if (now_ns - last_byte_ns_ > silence_ns_) {  // a gap: whatever came before is finished
    discarded_ += used_;
    used_ = 0;
    discarding_ = false;
  }
  last_byte_ns_ = now_ns;
  while (r.consumed < in.size()) {
    const std::uint8_t b = in[r.consumed++];
    if (discarding_) {
      ++discarded_;
      continue;
    }
    buf_[used_++] = b;
    const int want = rtu_request_length({buf_.data(), used_});
    const bool known = want > 0;
    if ((known && used_ == static_cast<std::size_t>(want)) || (!known && want < 0 && crc_ok(buf_.data(), used_))) {
      frame_len_ = used_;
      frame_pending_ = true;
      if (crc_ok(buf_.data(), used_)) {
        r.event = RtuEvent::frame;
      } else {
        r.event = RtuEvent::bad_crc;
        discarding_ = true;
      }
      return r;
    }
    if (used_ == kMaxRtuAdu || (known && static_cast<std::size_t>(want) > kMaxRtuAdu)) {
      discarded_ += used_;
      used_ = 0;
      discarding_ = true;
      r.event = RtuEvent::too_long;
      return r;
    }
  }
  return r;
}

}  // namespace mwd::daemon::plc
