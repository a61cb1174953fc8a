// Logging to stderr with sd-daemon priority prefixes ("<3>" error ... "<7>"
// debug), which journald turns into priorities. Messages are rate-limited
// per cause: a bus spewing bad frames gives a few lines and then a summary of
// how many were suppressed, not a flooded journal. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace mwd::daemon::log {

enum class Level : int { error = 3, warning = 4, notice = 5, info = 6, debug = 7 };

void set_min_level(Level level) noexcept;

// Always written (start-up, configuration, shutdown).
void write(Level level, std::string_view message) noexcept;

// Rate-limited by cause: at most `burst` messages per `window_s` for the
// same cause; the rest are counted and summarised when the window ends.
void limited(Level level, std::string_view cause, std::string_view message, int burst = 5,
             double window_s = 60.0) noexcept;

// The same for a message that is formatted only if it is written: for the
// per-frame and I/O paths, where building a message that the limiter then
// drops would cost an allocation each time. format(buf, cap) writes the
// message into buf (a fixed buffer of cap bytes) and returns its length, or
// the length it would have had, as snprintf does: it is cut to cap - 1.
// Nothing is allocated, except the first time a cause is seen.
template <typename Formatter>
void limited_format(Level level, std::string_view cause, const Formatter& format, int burst = 5,
                    double window_s = 60.0) noexcept;

using MessageFormat = std::size_t (*)(const void* ctx, char* buf, std::size_t cap) noexcept;
void limited_format(Level level, std::string_view cause, MessageFormat format, const void* ctx, int burst,
                    double window_s) noexcept;

template <typename Formatter>
void limited_format(Level level, std::string_view cause, const Formatter& format, int burst, double window_s) noexcept {
  static_assert(std::is_nothrow_invocable_r_v<std::size_t, const Formatter&, char*, std::size_t>);
  limited_format(
      level, cause,
      [](const void* f, char* buf, std::size_t cap) noexcept { return (*static_cast<const Formatter*>(f))(buf, cap); },
      &format, burst, window_s);
}

inline void error(std::string_view m) noexcept { write(Level::error, m); }
inline void warning(std::string_view m) noexcept { write(Level::warning, m); }
inline void notice(std::string_view m) noexcept { write(Level::notice, m); }
inline void info(std::string_view m) noexcept { write(Level::info, m); }

}  // namespace mwd::daemon::log
