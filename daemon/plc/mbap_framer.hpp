// Reassembles Modbus-TCP frames (MBAP header + PDU) from a byte stream that
// arrives in arbitrary pieces, so the epoll loop never waits for the rest of
// a frame. Bounded: one frame (at most 260 bytes) is held per connection.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace mwd::daemon::plc {

inline constexpr std::size_t kMbapHeader = 7;  // transaction(2) protocol(2) length(2) unit(1)
inline constexpr std::size_t kMaxTcpAdu = 6 + 1 + 253;

enum class MbapState {
  need_more,     // keep feeding
  frame,         // frame() holds one complete ADU; call next() when done with it
  bad_protocol,  // protocol id is not 0: the stream cannot be trusted any further
  bad_length,    // length field outside 2..254 (unit id + 1..253 bytes of PDU)
};

class MbapFramer {
 public:
  // Takes bytes until a frame is complete or the header is bad; returns how
  // many bytes of `in` it took (the rest belong to the next frame).
  std::size_t push(std::span<const std::uint8_t> in) noexcept;
  MbapState state() const noexcept { return state_; }
  std::span<const std::uint8_t> frame() const noexcept { return {buf_.data(), used_}; }
  void next() noexcept;  // after a frame: start on the next one
  bool partial() const noexcept { return used_ > 0 && state_ == MbapState::need_more; }

  static std::uint16_t transaction_id(std::span<const std::uint8_t> adu) noexcept {
    return static_cast<std::uint16_t>(adu[0] << 8 | adu[1]);
  }
  static std::uint8_t unit_id(std::span<const std::uint8_t> adu) noexcept { return adu[6]; }
  static std::span<const std::uint8_t> pdu(std::span<const std::uint8_t> adu) noexcept {
    return adu.subspan(kMbapHeader);
  }

 private:
  std::array<std::uint8_t, kMaxTcpAdu> buf_{};
  std::size_t used_ = 0;
  std::size_t expected_ = 0;  // whole ADU length once the header is in
  MbapState state_ = MbapState::need_more;
};

}  // namespace mwd::daemon::plc
