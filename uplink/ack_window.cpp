#include "uplink/ack_window.hpp"

#include <algorithm>

namespace mwd::uplink {

void AckWindow::reset(std::uint64_t cursor) {
  cursor_ = cursor;
  last_published_ = cursor;
  order_.clear();
  by_mid_.clear();
}

bool AckWindow::published(int mid, std::uint64_t id) {
  if (id <= last_published_) return false;
  last_published_ = id;
  order_.push_back({id, false});
  by_mid_[mid] = id;
  return true;
}

bool AckWindow::acknowledged(int mid) {
  const auto it = by_mid_.find(mid);
  if (it == by_mid_.end()) return false;
  const std::uint64_t id = it->second;
  by_mid_.erase(it);
  // order_ is sorted by id: find the survey by binary search.
  const auto sent =
      std::lower_bound(order_.begin(), order_.end(), id, [](const Sent& s, std::uint64_t v) { return s.id < v; });
  if (sent == order_.end() || sent->id != id) return false;
  sent->acked = true;
  bool moved = false;
  while (!order_.empty() && order_.front().acked) {
    cursor_ = order_.front().id;
    order_.pop_front();
    moved = true;
  }
  return moved;
}

}  // namespace mwd::uplink
