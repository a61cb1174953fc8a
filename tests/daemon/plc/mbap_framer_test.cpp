#include "daemon/plc/mbap_framer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mwd::daemon::plc {
namespace {

using Bytes = std::vector<std::uint8_t>;
const Bytes kRead{0x12, 0x34, 0x00, 0x00, 0x00, 0x06, 0x01, 0x03, 0x00, 0x0A, 0x00, 0x02};

// Feeds `stream` in pieces of `step` bytes; collects frames and the final state.
struct Fed {
  std::vector<Bytes> frames;
  MbapState end = MbapState::need_more;
  bool partial = false;
};
Fed feed(const Bytes& stream, std::size_t step) {
  MbapFramer f;
  Fed out;
  std::size_t pos = 0;
  while (pos < stream.size()) {
    std::span<const std::uint8_t> in(stream.data() + pos, std::min(step, stream.size() - pos));
    pos += in.size();
    while (!in.empty()) {
      in = in.subspan(f.push(in));
      if (f.state() == MbapState::frame) {
        out.frames.emplace_back(f.frame().begin(), f.frame().end());
        f.next();
      } else if (f.state() != MbapState::need_more) {
        out.end = f.state();
        return out;
      }
    }
  }
  out.partial = f.partial();
  return out;
}

TEST(PlcMbapFramer, WholeFrameAndByteByByte) {
  for (const std::size_t step : {1u, 2u, 7u, 12u, 100u}) {
    const Fed r = feed(kRead, step);
    ASSERT_EQ(r.frames.size(), 1u) << step;
    EXPECT_EQ(r.frames[0], kRead);
    EXPECT_FALSE(r.partial);
  }
  EXPECT_EQ(MbapFramer::transaction_id(kRead), 0x1234);
  EXPECT_EQ(MbapFramer::unit_id(kRead), 1);
  EXPECT_EQ(MbapFramer::pdu(kRead).size(), 5u);
}

TEST(PlcMbapFramer, PipelinedFramesAndAPartialOne) {
  Bytes stream = kRead;
  stream.insert(stream.end(), kRead.begin(), kRead.end());
  stream.insert(stream.end(), kRead.begin(), kRead.begin() + 9);
  for (const std::size_t step : {1u, 5u, 33u}) {
    const Fed r = feed(stream, step);
    EXPECT_EQ(r.frames.size(), 2u);
    EXPECT_TRUE(r.partial);
    EXPECT_EQ(r.end, MbapState::need_more);
  }
}

TEST(PlcMbapFramer, RefusesBadHeaders) {
  Bytes bad_proto = kRead;
  bad_proto[3] = 1;
  EXPECT_EQ(feed(bad_proto, 3).end, MbapState::bad_protocol);
  for (const unsigned len : {0u, 1u, 255u, 0xFFFFu}) {
    Bytes b = kRead;
    b[4] = static_cast<std::uint8_t>(len >> 8);
    b[5] = static_cast<std::uint8_t>(len);
    EXPECT_EQ(feed(b, 1).end, MbapState::bad_length) << len;
  }
}

TEST(PlcMbapFramer, LargestFrame) {
  Bytes b{0, 1, 0, 0, 0x00, 0xFE, 0xFF};
  b.resize(6 + 254, 0x10);
  const Fed r = feed(b, 64);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].size(), kMaxTcpAdu);
}

}  // namespace
}  // namespace mwd::daemon::plc
