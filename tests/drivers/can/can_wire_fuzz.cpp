// libFuzzer target: arbitrary frames through the decoder (both directions),
// the error-frame decoder and the counter pairing. Checks that decoding never
// misbehaves, that what decodes re-encodes to the same bytes, and that the
// pairer's bookkeeping stays consistent.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/can/can_codec.hpp"
#include "drivers/can/error_frame.hpp"
#include "drivers/can/sample_pairer.hpp"

using namespace mwd::drivers::can;
using mwd::drivers::RawFrame;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CanLinkConfig config;
  config.node_id = 5;
  config.fd = size > 0 && (data[0] & 1u) != 0;
  const CanCodec codec(config);
  SamplePairer pairer(50'000'000);
  std::size_t i = size > 0 ? 1 : 0;
  std::int64_t t = 0;
  std::int64_t outstanding = 0;  // halves the pairer should be holding
  // Each record: id (2 bytes), flags (1), length (1), then that many data bytes.
  while (i + 4 <= size) {
    CanFrame f;
    f.id = static_cast<std::uint32_t>(data[i] | (data[i + 1] << 8)) & 0x7FFu;
    const std::uint8_t flags = data[i + 2];
    f.extended = (flags & 1u) != 0;
    f.remote = (flags & 2u) != 0;
    f.fd = (flags & 4u) != 0;
    const bool is_error = (flags & 8u) != 0;
    f.len = static_cast<std::uint8_t>(data[i + 3] % 65u);
    i += 4;
    const std::size_t n = f.len < size - i ? f.len : size - i;
    for (std::size_t k = 0; k < n; ++k) f.data[k] = data[i + k];
    i += n;
    t += static_cast<std::int64_t>(flags >> 4) * 5'000'000;

    if (is_error) {
      (void)decode_error_frame(f.id | (static_cast<std::uint32_t>(flags) << 16), f.payload()).describe();
      continue;
    }
    (void)codec.decode_from_master(f);
    const DecodedMessage m = codec.decode_from_tool(f);
    if (m.status != DecodeStatus::ok) continue;
    if (m.kind == MessageKind::gravity_half || m.kind == MessageKind::field_half) {
      const bool g = m.kind == MessageKind::gravity_half;
      const CanFrame again = g ? codec.tpdo1(m.g, m.counter) : codec.tpdo2(m.h, m.counter);
      check(again.len == f.len);
      for (std::size_t k = 0; k < f.len; ++k) check(again.data[k] == f.data[k]);
      RawFrame out;
      const OfferResult r = pairer.offer(g ? Half::gravity : Half::field, g ? m.g : m.h, m.counter, {t, t}, out);
      check(r.dropped <= 1);
      outstanding += r.complete ? -1 : 1 - static_cast<std::int64_t>(r.dropped);
      if (r.complete) check(out.counter == m.counter && out.mono_ns <= t);
    } else if (m.kind == MessageKind::full_sample) {
      check(f.fd && f.len == kFdSampleLength);
    }
    if ((flags & 0x10u) != 0) outstanding -= pairer.expire(t);
    check(static_cast<std::int64_t>(pairer.pending()) == outstanding);
    check(pairer.pending() <= 256);
  }
  return 0;
}
