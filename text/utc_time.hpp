// The one formatter of UTC times as text, and the one reader of them. Every form floors the time to its
// last digit (a time is never shown later than it was), and reaches over the
// whole range of nanoseconds since the epoch in an int64 (1677 to 2262).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mwd::text {

enum class UtcForm : std::uint8_t {
  iso_milli,        // 2026-07-02T14:03:21.123Z     (survey records, the survey log's header)
  iso_micro,        // 2026-12-14T04:05:06.789123Z  (the display protocol's "time")
  spaced_seconds,   // 2026-07-02 14:03:21Z         (tables for people)
  compact_seconds,  // 20260702T140321Z             (file names)
};

// Room for the longest form and its NUL.
inline constexpr std::size_t kUtcTextMax = 32;

// Writes the text and a NUL into out (kUtcTextMax bytes); returns its length.
// No allocation, no time zone database: it runs on the daemon's output path.
std::size_t format_utc_time(std::int64_t utc_ns, UtcForm form, char* out) noexcept;
std::string utc_time_text(std::int64_t utc_ns, UtcForm form);

// Reads "YYYY-MM-DDTHH:MM:SS[.fraction]Z" (RFC 3339 in UTC: the T and Z in
// either case, or "+00:00" for the Z; a leap second's :60 is taken as the
// next second) into ns since the epoch. The fraction's digits beyond the
// ninth are dropped (floored, as the formatter does). Anything else, or a
// date that does not exist, gives nullopt.
std::optional<std::int64_t> parse_utc_time(std::string_view text) noexcept;

}  // namespace mwd::text
