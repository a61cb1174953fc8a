// What the PLC server has seen, for STATUS, the log and the diagnostic
// registers. Counters only grow; they are read on the loop thread.
#pragma once

#include <cstdint>

namespace mwd::daemon::plc {

struct PlcCounters {
  std::uint64_t clients = 0;               // TCP connections open now
  std::uint64_t accepted = 0;              // TCP connections accepted
  std::uint64_t refused = 0;               // refused at accept: address not in [plc] allow
  std::uint64_t slow_readers_dropped = 0;  // disconnected: stopped reading replies
  std::uint64_t idle_closed = 0;           // closed after idle_timeout_s
  std::uint64_t evicted = 0;               // closed for a new connection: max_clients reached
  std::uint64_t deadline_closed = 0;       // closed: first_request_timeout_s or request_timeout_s
  std::uint64_t replaced = 0;              // closed for a newer one from the same address: max_per_source
  std::uint64_t bad_frames = 0;            // malformed MBAP headers (disconnected)
  std::uint64_t requests = 0;              // requests answered (TCP + RTU)
  std::uint64_t exceptions = 0;            // of which answered with an exception
  std::uint64_t rtu_crc_errors = 0;        // RTU frames addressed to us with a bad CRC
  std::uint64_t rtu_discarded = 0;         // RTU bytes dropped while resynchronising
};

}  // namespace mwd::daemon::plc
