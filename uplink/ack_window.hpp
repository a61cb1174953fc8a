// Which surveys the broker has acknowledged. Surveys are published in id
// order; each PUBACK marks one. The cursor is the highest id up to which
// every published survey is acknowledged: acknowledgements that arrive out of
// order (a broker may answer in any order) wait until the gap before them
// closes. Survey ids may have gaps (a survey that was never logged); only
// what was published counts. Pure logic: no I/O.
#pragma once

#include <cstdint>
#include <deque>
#include <unordered_map>

namespace mwd::uplink {

class AckWindow {
 public:
  // Forgets everything in flight (a lost connection: what was not
  // acknowledged is published again) and starts from `cursor`.
  void reset(std::uint64_t cursor);

  // A survey was handed to the client library as message `mid`. Ids must
  // rise; false (and nothing recorded) for an id at or below the last one.
  bool published(int mid, std::uint64_t id);

  // The broker acknowledged message `mid`. True when the cursor moved.
  // Unknown mids (not a survey, or from before a reset) are ignored.
  bool acknowledged(int mid);

  std::uint64_t cursor() const noexcept { return cursor_; }
  std::size_t in_flight() const noexcept { return order_.size(); }

 private:
  struct Sent {
    std::uint64_t id;
    bool acked;
  };
  std::uint64_t cursor_ = 0;
  std::uint64_t last_published_ = 0;
  std::deque<Sent> order_;                         // published and not yet below the cursor, in id order
  std::unordered_map<int, std::uint64_t> by_mid_;  // mid -> survey id, until acknowledged
};

}  // namespace mwd::uplink
