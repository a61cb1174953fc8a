// The bytes queued for one client of a non-blocking stream socket, written
// as the socket takes them: the display server's clients, the PLC server's
// connections and mwd-uplink's link to mwdd all queue with it.
//
// enqueue() refuses what would take the queue past its byte limit (the caller
// decides what a client that does not read deserves: usually to be dropped).
// send_queued() writes until the queue is empty, the kernel's buffer is full,
// or the peer is gone, and never blocks. The buffer remembers whether the
// last write stopped on a full socket, so the caller knows when to add
// EPOLLOUT to its interest and when to take it away again.
//
// Written bytes are not erased one send at a time (each erase would move the
// rest of the queue): the queue keeps an offset, and moves what is left to
// the front only when the written part is at least as long as it, so each
// byte is moved at most once on average.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace mwd::daemon {

enum class EnqueueStatus {
  queued,
  over_limit,  // nothing queued: the queue would exceed its limit
  no_memory,   // nothing queued: the string could not grow
};

enum class SendStatus {
  sent_all,     // the queue is empty
  would_block,  // the socket is full: wait for EPOLLOUT
  peer_gone,    // the connection is broken; SendOutcome::error says why
};

struct SendOutcome {
  SendStatus status = SendStatus::sent_all;
  // wants_writable() changed with this call: re-arm the descriptor's epoll
  // interest, with EPOLLOUT if wants_writable() is now true, without it if not.
  bool interest_changed = false;
  int error = 0;  // errno of the failed send() when status is peer_gone
};

class OutboundBuffer {
 public:
  explicit OutboundBuffer(std::size_t limit_bytes) noexcept : limit_(limit_bytes) {}

  // Queues all of `bytes` or none of them.
  EnqueueStatus enqueue(std::string_view bytes) noexcept;
  // send_pending() (send_pending.hpp) on `fd`: until done, full or broken.
  SendOutcome send_queued(int fd) noexcept;

  // Whether `n` more bytes fit under the limit.
  bool has_room_for(std::size_t n) const noexcept { return n <= limit_ - pending_bytes(); }
  std::size_t pending_bytes() const noexcept { return bytes_.size() - sent_; }
  bool empty() const noexcept { return sent_ == bytes_.size(); }
  std::size_t limit() const noexcept { return limit_; }
  // True after a send_queued() that stopped on a full socket, until one that
  // empties the queue: the descriptor's epoll interest should hold EPOLLOUT.
  bool wants_writable() const noexcept { return wants_writable_; }

  // Space for `n` bytes before the first enqueue(); false if there is no memory.
  bool reserve_bytes(std::size_t n) noexcept;
  // Forgets what is queued and the writable interest: for a connection that
  // is closed or replaced by a new one.
  void discard_queued() noexcept;

 private:
  void compact() noexcept;

  std::string bytes_;
  std::size_t sent_ = 0;  // bytes_[0, sent_) are written
  std::size_t limit_;
  bool wants_writable_ = false;
};

}  // namespace mwd::daemon
