#include "daemon/plc/mbap_framer.hpp"

#include <algorithm>
#include <cstring>

namespace mwd::daemon::plc {

std::size_t MbapFramer::push(std::span<const std::uint8_t> in) noexcept {
  if (state_ != MbapState::need_more) return 0;
  std::size_t taken = 0;
  if (used_ < kMbapHeader) {
    const std::size_t n = std::min(kMbapHeader - used_, in.size());
    std::memcpy(buf_.data() + used_, in.data(), n);
    used_ += n;
    taken += n;
    if (used_ < kMbapHeader) return taken;
    const unsigned protocol = static_cast<unsigned>(buf_[2] << 8 | buf_[3]);
    const unsigned length = static_cast<unsigned>(buf_[4] << 8 | buf_[5]);
    if (protocol != 0) {
      state_ = MbapState::bad_protocol;
      return taken;
    }
    if (length < 2 || length > 254) {
      state_ = MbapState::bad_length;
      return taken;
    }
    expected_ = 6 + length;
  }
  const std::size_t n = std::min(expected_ - used_, in.size() - taken);
  std::memcpy(buf_.data() + used_, in.data() + taken, n);
  used_ += n;
  taken += n;
  if (used_ == expected_) state_ = MbapState::frame;
  return taken;
}

void MbapFramer::next() noexcept {
  used_ = 0;
  expected_ = 0;
  state_ = MbapState::need_more;
}

}  // namespace mwd::daemon::plc
