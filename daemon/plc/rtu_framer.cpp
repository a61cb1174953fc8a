#include "daemon/plc/rtu_framer.hpp"

#include <algorithm>
#include <cstring>

namespace mwd::daemon::plc {

int rtu_request_length(std::span<const std::uint8_t> h) noexcept {
  if (h.size() < 2) return 0;
  switch (h[1]) {
    case 0x01:
    case 0x02:
    case 0x03:
    case 0x04:
    case 0x05:
    case 0x06: return 8;
    case 0x07:
    case 0x0B:
    case 0x0C:
    case 0x11: return 4;
    case 0x16: return 10;
    case 0x0F:
    case 0x10: return h.size() < 7 ? 0 : 9 + h[6];
    case 0x17: return h.size() < 11 ? 0 : 13 + h[10];
    case 0x14:
    case 0x15: return h.size() < 3 ? 0 : 5 + h[2];
    default: return -1;
  }
}

int rtu_reply_length(std::span<const std::uint8_t> h) noexcept {
  if (h.size() < 2) return 0;
  if (h[1] & 0x80) return 5;  // exception: address, function | 0x80, code, CRC
  switch (h[1]) {
    case 0x01:
    case 0x02:
    case 0x03:
    case 0x04:
    case 0x0C:
    case 0x11:
    case 0x14:
    case 0x15:
    case 0x17: return h.size() < 3 ? 0 : 5 + h[2];  // address, function, byte count, data, CRC
    case 0x05:
    case 0x06:
    case 0x0B:
    case 0x0F:
    case 0x10: return 8;
    case 0x07: return 5;
    case 0x16: return 10;
    default: return -1;
  }
}

namespace {

enum class Kind { none, request, reply };

// What a complete n-byte run with a good CRC is. `unknown_ok`: an unknown
// function code counts as a request (aligned starts only).
Kind kind_of(std::span<const std::uint8_t> f, bool unknown_ok) noexcept {
  const int n = static_cast<int>(f.size());
  const int rq = rtu_request_length(f), rp = rtu_reply_length(f);
  if (rq == n) return Kind::request;
  if (rp == n) return Kind::reply;
  if (rq < 0 && rp < 0 && unknown_ok) return Kind::request;
  return Kind::none;
}

// An aligned candidate is dead once it has passed every length it could have.
bool dead(std::span<const std::uint8_t> f) noexcept {
  const int n = static_cast<int>(f.size());
  const int rq = rtu_request_length(f), rp = rtu_reply_length(f);
  if (rq == 0 || rp == 0) return false;  // a length still to be read
  if (rq < 0 && rp < 0) return false;    // unknown function: searched for up to 256 bytes
  const auto passed = [&](int len) { return len < 0 || len <= n || len > static_cast<int>(kMaxRtuAdu); };
  return passed(rq) && passed(rp);
}

}  // namespace

void RtuFramer::drop_front(std::size_t n) noexcept {
  n = std::min(n, used_);
  std::memmove(buf_.data(), buf_.data() + n, used_ - n);
  std::memmove(crc_.data(), crc_.data() + n, (used_ - n) * sizeof(crc_[0]));
  used_ -= n;
}

void RtuFramer::settle() noexcept {
  switch (pending_) {
    case RtuEvent::frame:
      discarded_ += frame_off_;
      drop_front(frame_off_ + frame_len_);
      aligned_ = true;
      break;
    case RtuEvent::bad_crc:  // its first byte starts nothing: try the positions after it
      ++discarded_;
      drop_front(1);
      aligned_ = false;
      break;
    case RtuEvent::too_long:
    case RtuEvent::none: break;
  }
  pending_ = RtuEvent::none;
  frame_off_ = frame_len_ = 0;
}

RtuEvent RtuFramer::scan() noexcept {
  const std::span<const std::uint8_t> all(buf_.data(), used_);
  if (aligned_) {
    if (used_ >= 4 && crc_[0] == 0) {
      const Kind k = kind_of(all, true);
      if (k != Kind::none) {
        frame_off_ = 0;
        frame_len_ = used_;
        frame_request_ = k == Kind::request;
        return RtuEvent::frame;
      }
    }
    if (dead(all)) {
      frame_off_ = 0;
      frame_len_ = used_;
      return RtuEvent::bad_crc;
    }
    return RtuEvent::none;
  }
  // Resynchronising: a frame of known length ending at this byte, from any position.
  for (std::size_t p = 0; p + 4 <= used_; ++p) {
    if (crc_[p] != 0) continue;
    const Kind k = kind_of(all.subspan(p), false);
    if (k == Kind::none) continue;
    frame_off_ = p;
    frame_len_ = used_ - p;
    frame_request_ = k == Kind::request;
    return RtuEvent::frame;
  }
  return RtuEvent::none;
}

bool RtuFramer::buffered() const noexcept {
  if (pending_ == RtuEvent::frame) return used_ > frame_off_ + frame_len_;
  if (pending_ == RtuEvent::bad_crc) return used_ > 1;
  return used_ > 0;
}

RtuEvent RtuFramer::at_silence() noexcept {
  settle();
  const std::span<const std::uint8_t> all(buf_.data(), used_);
  for (std::size_t p = 0; p + 4 <= used_; ++p) {
    if (crc_[p] != 0) continue;
    const Kind k = kind_of(all.subspan(p), p == 0 && aligned_);
    if (k == Kind::none) continue;
    frame_off_ = p;
    frame_len_ = used_ - p;
    frame_request_ = k == Kind::request;
    pending_ = RtuEvent::frame;
    return RtuEvent::frame;
  }
  discarded_ += used_;
  used_ = 0;
  aligned_ = true;
  return RtuEvent::none;
}

RtuFramer::Result RtuFramer::push(std::span<const std::uint8_t> in, std::int64_t now_ns) noexcept {
  Result r;
  settle();
  if (in.empty()) return r;
  if (now_ns - last_byte_ns_ > silence_ns_) {  // a gap: whatever came before is finished
    discarded_ += used_;
    used_ = 0;
    aligned_ = true;
  }
  last_byte_ns_ = now_ns;
  while (r.consumed < in.size()) {
    const std::uint8_t b = in[r.consumed++];
    bool overflow = false;
    if (used_ == kMaxRtuAdu) {  // no frame is longer: the oldest byte starts none
      overflow = aligned_;
      ++discarded_;
      drop_front(1);
      aligned_ = false;
    }
    buf_[used_] = b;
    crc_[used_] = 0xFFFF;
    ++used_;
    for (std::size_t p = 0; p < used_; ++p) crc_[p] = crc16_update(crc_[p], b);
    RtuEvent e = scan();
    if (e == RtuEvent::none && overflow) {
      frame_off_ = frame_len_ = 0;
      e = RtuEvent::too_long;
    }
    if (e != RtuEvent::none) {
      r.event = pending_ = e;
      return r;
    }
  }
  return r;
}

}  // namespace mwd::daemon::plc
