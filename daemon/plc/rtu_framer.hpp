// Reassembles Modbus-RTU request frames (address, PDU, CRC-16) from serial
// bytes without ever waiting: the frame length follows from the function
// code, a silence longer than the inter-frame gap starts a new frame, and a
// bad CRC drops everything up to the next silence (resynchronisation).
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

enum class RtuEvent {
  none,       // need more
  frame,      // frame() is a complete ADU with a good CRC
  bad_crc,    // frame() is the candidate that failed; discarding until silence
  too_long,   // no valid frame within 256 bytes; discarding until silence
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
  std::span<const std::uint8_t> frame() const noexcept { return {buf_.data(), frame_len_}; }
  std::uint64_t discarded_bytes() const noexcept { return discarded_; }

 private:
  std::array<std::uint8_t, kMaxRtuAdu> buf_{};
  std::size_t used_ = 0;
  std::size_t frame_len_ = 0;
  bool discarding_ = false;
  bool frame_pending_ = false;  // the last event left a frame in buf_
  std::int64_t last_byte_ns_ = 0;
  std::int64_t silence_ns_;
  std::uint64_t discarded_ = 0;
};

}  // namespace mwd::daemon::plc
