#include "drivers/can/sample_pairer.hpp"

#include <limits>

namespace mwd::drivers::can {

OfferResult SamplePairer::offer(Half half, const std::array<std::int16_t, 3>& values, std::uint8_t counter,
                                std::uint8_t temperature_byte, ReceiveTime at, RawFrame& out) noexcept {
  OfferResult r;
  Slot& s = slots_[counter];
  if (s.has_g || s.has_h) {
    // A slot holds at most one half. The same half again, or a partner older
    // than the timeout, means the held half's own partner was lost: drop it.
    const bool same_half = half == Half::gravity ? s.has_g : s.has_h;
    const bool stale = at.mono_ns - s.first.mono_ns > timeout_ns_;
    if (!same_half && !stale) {
      out = RawFrame{};
      out.mono_ns = s.first.mono_ns;
      out.utc_ns = s.first.utc_ns;
      out.g = half == Half::gravity ? values : s.g;
      out.h = half == Half::field ? values : s.h;
      out.counter = counter;
      if (temperature_) {
        const std::uint8_t low = half == Half::gravity ? temperature_byte : s.temperature_byte;
        const std::uint8_t high = half == Half::field ? temperature_byte : s.temperature_byte;
        out.temperature = static_cast<std::int16_t>(static_cast<std::uint16_t>(low | high << 8));
      }
      s = Slot{};
      --pending_;
      r.complete = true;
      return r;
    }
    s = Slot{};
    --pending_;
    r.dropped = 1;
  }
  if (half == Half::gravity) {
    s.g = values;
    s.has_g = true;
  } else {
    s.h = values;
    s.has_h = true;
  }
  s.temperature_byte = temperature_byte;
  s.first = at;
  ++pending_;
  return r;
}

std::uint32_t SamplePairer::expire(std::int64_t now_mono_ns) noexcept {
  if (pending_ == 0) return 0;
  std::uint32_t dropped = 0;
  for (Slot& s : slots_) {
    if ((s.has_g || s.has_h) && now_mono_ns - s.first.mono_ns > timeout_ns_) {
      s = Slot{};
      ++dropped;
    }
  }
  pending_ -= dropped;
  return dropped;
}

std::int64_t SamplePairer::next_deadline() const noexcept {
  std::int64_t best = std::numeric_limits<std::int64_t>::max();
  if (pending_ == 0) return best;
  for (const Slot& s : slots_)
    if ((s.has_g || s.has_h) && s.first.mono_ns + timeout_ns_ < best) best = s.first.mono_ns + timeout_ns_;
  return best;
}

void SamplePairer::clear() noexcept {
  slots_.fill(Slot{});
  pending_ = 0;
}

}  // namespace mwd::drivers::can
