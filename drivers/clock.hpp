// The two clocks every frame carries: CLOCK_MONOTONIC for intervals and
// timeouts, CLOCK_REALTIME (UTC) for the record. Nanoseconds as int64.
#pragma once

#include <time.h>

#include <cstdint>

namespace mwd {

inline std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
inline std::int64_t monotonic_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }
inline std::int64_t realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }
// Seconds, for loops that count their timeouts in seconds (mwd-uplink).
inline double monotonic_s() noexcept { return static_cast<double>(monotonic_ns()) * 1e-9; }
// A non-negative number of seconds as the timespec that ppoll and sigtimedwait take.
inline timespec timespec_of_seconds(double s) noexcept {
  if (!(s > 0.0)) s = 0.0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(s);
  ts.tv_nsec = static_cast<long>((s - static_cast<double>(ts.tv_sec)) * 1e9);
  return ts;
}

}  // namespace mwd
