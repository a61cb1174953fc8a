// Logging to stderr with sd-daemon priority prefixes ("<3>" error ... "<7>"
// debug), which journald turns into priorities. Messages are rate-limited
// per cause: a bus spewing bad frames gives a few lines and then a summary of
// how many were suppressed, not a flooded journal. Thread-safe.
#pragma once

#include <cstdint>
#include <string_view>

namespace mwd::daemon::log {

enum class Level : int { error = 3, warning = 4, notice = 5, info = 6, debug = 7 };

void set_min_level(Level level) noexcept;

// Always written (start-up, configuration, shutdown).
void write(Level level, std::string_view message) noexcept;

// Rate-limited by cause: at most `burst` messages per `window_s` for the
// same cause; the rest are counted and summarised when the window ends.
void limited(Level level, std::string_view cause, std::string_view message, int burst = 5,
             double window_s = 60.0) noexcept;

inline void error(std::string_view m) noexcept { write(Level::error, m); }
inline void warning(std::string_view m) noexcept { write(Level::warning, m); }
inline void notice(std::string_view m) noexcept { write(Level::notice, m); }
inline void info(std::string_view m) noexcept { write(Level::info, m); }

}  // namespace mwd::daemon::log
