// libFuzzer: any byte stream from a PLC, in any split, gives frames, a
// refusal or "need more", and every frame gets a reply or an exception of
// the right shape; the RTU framer sees the same bytes. Never a crash.
#include <cstddef>
#include <cstdint>
#include <span>

#include "daemon/plc/mbap_framer.hpp"
#include "daemon/plc/modbus_request.hpp"
#include "daemon/plc/rtu_framer.hpp"

using namespace mwd::daemon::plc;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t step = 1 + data[0] % 64;  // the first byte chooses how the stream is split
  std::span<const std::uint8_t> stream(data + 1, size - 1);

  MbapFramer tcp;
  RtuFramer rtu(5'000'000);
  RegisterImage image{};
  std::uint8_t out[kMaxPdu];
  std::int64_t t = 0;
  for (std::size_t pos = 0; pos < stream.size(); pos += step) {
    std::span<const std::uint8_t> piece = stream.subspan(pos, std::min(step, stream.size() - pos));
    t += (piece[0] & 0x80) ? 10'000'000 : 100'000;  // some pieces come after a silence
    std::span<const std::uint8_t> in = piece;
    while (!in.empty() && tcp.state() == MbapState::need_more) {
      in = in.subspan(tcp.push(in));
      if (tcp.state() != MbapState::frame) continue;
      const auto adu = tcp.frame();
      if (adu.size() < 8 || adu.size() > kMaxTcpAdu) __builtin_trap();
      bool exc = false;
      const std::size_t n = answer_request(
          MbapFramer::pdu(adu), [](RegisterImage&) {}, out, exc);
      if (exc ? n != 2 : (n < 4 || n != 2u + out[1] || out[0] != adu[7])) __builtin_trap();
      tcp.next();
    }
    in = piece;
    while (!in.empty()) {
      const auto r = rtu.push(in, t);
      if (r.consumed == 0) __builtin_trap();  // always progresses
      in = in.subspan(r.consumed);
      if (r.event == RtuEvent::frame) {
        const auto f = rtu.frame();
        if (f.size() < 4 || f.size() > kMaxRtuAdu || mwd::crc16(f) != 0) __builtin_trap();
        bool exc = false;
        answer_request(
            f.subspan(1, f.size() - 3), [&](RegisterImage& img) { img = image; }, out, exc);
      }
    }
    if (piece.back() & 0x40 && rtu.buffered() && rtu.at_silence() == RtuEvent::frame) {  // the line falls quiet
      const auto f = rtu.frame();
      if (f.size() < 4 || f.size() > kMaxRtuAdu || mwd::crc16(f) != 0) __builtin_trap();
    }
  }
  return 0;
}
