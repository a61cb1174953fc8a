// Writing a client's queued bytes on a non-blocking socket: send until done,
// the kernel buffer is full, or the peer is gone. The loop under
// OutboundBuffer::send_queued() (outbound_buffer.hpp), which servers use; the
// caller owns the epoll interest.
#pragma once

#include <sys/socket.h>

#include <cerrno>
#include <cstddef>
#include <string>

namespace mwd::daemon {

enum class SendResult { done, would_block, peer_gone };

inline SendResult send_pending(int fd, const std::string& out, std::size_t& offset) noexcept {
  while (offset < out.size()) {
    const ssize_t n = ::send(fd, out.data() + offset, out.size() - offset, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      offset += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return SendResult::would_block;
    return SendResult::peer_gone;
  }
  return SendResult::done;
}

}  // namespace mwd::daemon
