#include "daemon/base/outbound_buffer.hpp"

#include <sys/socket.h>

#include <cerrno>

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
  while (sent_ < bytes_.size()) {
    const ssize_t n = ::send(fd, bytes_.data() + sent_, bytes_.size() - sent_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent_ += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      outcome.status = SendStatus::would_block;
      outcome.interest_changed = !wants_writable_;
      wants_writable_ = true;
      return outcome;
    }
    outcome.status = SendStatus::peer_gone;
    outcome.error = n < 0 ? errno : EPIPE;  // send() of a non-empty buffer returns 0 on no socket we use
    return outcome;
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
