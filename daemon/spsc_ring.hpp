// Bounded lock-free single-producer/single-consumer ring. The producer
// never blocks: when the ring is full, begin_write() returns nullptr and the
// caller counts the drop. Slots are filled in place (no copy through a
// temporary) and published with release/acquire ordering.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>

namespace mwd::daemon {

template <typename T>
class SpscRing {
 public:
  // capacity is rounded up to a power of two (at least 2).
  explicit SpscRing(std::size_t capacity) {
    if (capacity < 2 || capacity > (std::size_t{1} << 30))
      throw std::invalid_argument("ring capacity must be between 2 and 2^30");
    std::size_t c = 2;
    while (c < capacity) c <<= 1;
    mask_ = c - 1;
    slots_ = std::make_unique_for_overwrite<T[]>(c);  // untouched slots cost no RSS
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }

  // Producer side.
  T* begin_write() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return nullptr;  // full
    }
    return &slots_[head & mask_];
  }
  void commit_write() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }
  bool push(const T& v) noexcept {
    T* slot = begin_write();
    if (!slot) return false;
    *slot = v;
    commit_write();
    return true;
  }

  // Consumer side.
  T* begin_read() noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return nullptr;  // empty
    }
    return &slots_[tail & mask_];
  }
  void commit_read() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Approximate fill level (exact when called from either side while the other is idle).
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  // Producer and consumer indices on separate cache lines: no false sharing.
  alignas(64) std::atomic<std::size_t> head_{0};
  std::size_t cached_tail_ = 0;  // producer's view of tail
  alignas(64) std::atomic<std::size_t> tail_{0};
  std::size_t cached_head_ = 0;  // consumer's view of head
  alignas(64) std::size_t mask_ = 0;
  std::unique_ptr<T[]> slots_;
};

}  // namespace mwd::daemon
