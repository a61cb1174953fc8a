// Reassembles Modbus-RTU frames (address, PDU, CRC-16) from serial bytes
// without ever waiting. A slave on a shared RS-485 bus sees every frame on
// it: the master's requests to all slaves and the other slaves' replies,
// often with no more than the 3.5 characters of silence between them that
// the loop cannot always see. So:
//   - a silence longer than the inter-frame gap starts a new frame;
//   - after a silence or a complete frame the next frame's length follows
//     from its function code, read as a request or as a reply (whichever
//     length the CRC confirms), so other slaves' replies are stepped over
//     and the request after them is seen even without a visible silence;
//   - a frame that fails its CRC under every reading, or garbage, does not
//     deafen the slave until the next silence: from then on every byte
//     position is tried as the start of a frame of known length (a running
//     CRC per position), and the first complete frame found realigns it.
//   - when the line falls silent, a frame that ends at the last byte is
//     found wherever it starts (at_silence(), which the slave calls from a
//     timer): a request glued to garbage is answered one silence later.
// Unknown function codes are found by their CRC only at an aligned start.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/crc16.hpp"  // the frames' CRC (mwd::crc16)

namespace mwd::daemon::plc {

inline constexpr std::size_t kMaxRtuAdu = 256;

// Length of a request frame from its first bytes: 0 = need more bytes to
// tell, -1 = unknown function (the CRC is searched for instead).
int rtu_request_length(std::span<const std::uint8_t> head) noexcept;
// Length of a reply (or exception reply) frame, the same way.
int rtu_reply_length(std::span<const std::uint8_t> head) noexcept;

enum class RtuEvent {
  none,      // need more
  frame,     // frame() is a complete ADU with a good CRC (see frame_is_request())
  bad_crc,   // frame() is the candidate that failed its CRC under every reading; resynchronising
  too_long,  // no frame within 256 bytes of an aligned start; resynchronising
};

class RtuFramer {
 public:
  explicit RtuFramer(std::int64_t silence_ns) : silence_ns_(silence_ns) {}

  struct Result {
    std::size_t consumed = 0;
    RtuEvent event = RtuEvent::none;
  };
  // Bytes of `in` received at now_ns; stops after an event.
  Result push(std::span<const std::uint8_t> in, std::int64_t now_ns) noexcept;
  // The line has been silent for longer than the gap since the last byte:
  // what is buffered is finished. A frame that ends right there is found
  // from whatever position it starts (garbage glued to its front, or a
  // longer frame's start that swallowed it, cannot hide it); the rest is
  // dropped. Returns RtuEvent::frame or none.
  RtuEvent at_silence() noexcept;
  bool buffered() const noexcept;  // bytes that the last event leaves for at_silence() to look at
  // The frame of the last event; valid until the next push.
  std::span<const std::uint8_t> frame() const noexcept { return {buf_.data() + frame_off_, frame_len_}; }
  // For a frame event: it has a request's length (else a reply's: never answered).
  bool frame_is_request() const noexcept { return frame_request_; }
  std::uint64_t discarded_bytes() const noexcept { return discarded_; }
  bool aligned() const noexcept { return aligned_; }  // for the tests

 private:
  void drop_front(std::size_t n) noexcept;
  void settle() noexcept;  // applies the last event to the buffer
  RtuEvent scan() noexcept;

  std::array<std::uint8_t, kMaxRtuAdu> buf_{};
  std::array<std::uint16_t, kMaxRtuAdu> crc_{};  // crc_[p]: CRC of buf_[p..used_)
  std::size_t used_ = 0;
  std::size_t frame_off_ = 0, frame_len_ = 0;
  bool frame_request_ = false;
  RtuEvent pending_ = RtuEvent::none;  // the last event, applied at the next push
  bool aligned_ = true;                // buf_[0] starts right after a silence or a frame
  std::int64_t last_byte_ns_ = 0;
  std::int64_t silence_ns_;
  std::uint64_t discarded_ = 0;
};

}  // namespace mwd::daemon::plc
