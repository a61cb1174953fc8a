#include "daemon/base/outbound_buffer.hpp"

#include <cerrno>

#include "daemon/base/send_pending.hpp"

namespace mwd::daemon {

void OutboundBuffer::compact() noexcept {
  if (sent_ == 0) return;
  if (sent_ == bytes_.size()) {
    bytes_.clear();  // keeps the capacity
    sent_ = 0;
    return;
  }
  // Move the unsent tail only when it is no longer than what was written
  // since the last move: the cost is paid for by the bytes already sent.
  if (sent_ >= bytes_.size() - sent_) {
    bytes_.erase(0, sent_);
    sent_ = 0;
  }
}

EnqueueStatus OutboundBuffer::enqueue(std::string_view bytes) noexcept {
  if (!has_room_for(bytes.size())) return EnqueueStatus::over_limit;
  compact();
  try {
    bytes_.append(bytes);
  } catch (...) {
    return EnqueueStatus::no_memory;
  }
  return EnqueueStatus::queued;
}

SendOutcome OutboundBuffer::send_queued(int fd) noexcept {
  SendOutcome outcome;
  switch (send_pending(fd, bytes_, sent_)) {
    case SendResult::would_block:
      outcome.status = SendStatus::would_block;
      outcome.interest_changed = !wants_writable_;
      wants_writable_ = true;
      return outcome;
    case SendResult::peer_gone:
      outcome.status = SendStatus::peer_gone;
      outcome.error = errno != 0 ? errno : EPIPE;  // as the failed send() left it
      return outcome;
    case SendResult::done: break;
  }
  bytes_.clear();
  sent_ = 0;
  outcome.interest_changed = wants_writable_;
  wants_writable_ = false;
  return outcome;
}

bool OutboundBuffer::reserve_bytes(std::size_t n) noexcept {
  try {
    bytes_.reserve(n);
  } catch (...) {
    return false;
  }
  return true;
}

void OutboundBuffer::discard_queued() noexcept {
  bytes_.clear();
  sent_ = 0;
  wants_writable_ = false;
}

}  // namespace mwd::daemon
