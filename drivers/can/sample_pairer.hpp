// Pairs the two halves of a sample (TPDO1: gravity, TPDO2: field) by the
// tool's 8-bit sample counter. A half whose partner does not arrive within
// the timeout is dropped and counted; so is a half displaced by a newer one
// with the same counter (a lost partner 256 samples ago, or a duplicate).
// With the temperature channel, each half brings one byte of the tool's
// temperature (gravity the low byte, field the high) and the pair joins them.
// Fixed storage, no allocation: one slot per counter value.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/tool_link.hpp"

namespace mwd::drivers::can {

struct ReceiveTime {
  std::int64_t mono_ns = 0;
  std::int64_t utc_ns = 0;
};

enum class Half : std::uint8_t { gravity, field };

struct OfferResult {
  bool complete = false;      // out holds a complete frame (seq not set)
  std::uint32_t dropped = 0;  // halves dropped by this offer (displaced)
};

class SamplePairer {
 public:
  explicit SamplePairer(std::int64_t timeout_ns, bool temperature = false) noexcept
      : timeout_ns_(timeout_ns), temperature_(temperature) {}

  // Offers one half and its temperature byte (ignored without the channel).
  // The completed frame takes the receive time of the earlier half: that is
  // the closer one to when the tool sampled.
  OfferResult offer(Half half, const std::array<std::int16_t, 3>& values, std::uint8_t counter,
                    std::uint8_t temperature_byte, ReceiveTime at, RawFrame& out) noexcept;
  OfferResult offer(Half half, const std::array<std::int16_t, 3>& values, std::uint8_t counter, ReceiveTime at,
                    RawFrame& out) noexcept {
    return offer(half, values, counter, 0, at, out);
  }

  // Drops halves older than the timeout at now_mono_ns; returns how many.
  std::uint32_t expire(std::int64_t now_mono_ns) noexcept;

  // The earliest time a pending half will expire, or INT64_MAX when none.
  std::int64_t next_deadline() const noexcept;

  std::uint32_t pending() const noexcept { return pending_; }
  void clear() noexcept;

 private:
  struct Slot {
    bool has_g = false, has_h = false;
    std::array<std::int16_t, 3> g{}, h{};
    std::uint8_t temperature_byte = 0;  // the held half's
    ReceiveTime first;
  };
  std::int64_t timeout_ns_;
  bool temperature_;
  std::array<Slot, 256> slots_{};
  std::uint32_t pending_ = 0;  // slots holding one half
};

}  // namespace mwd::drivers::can
