#include "daemon/base/log.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

namespace mwd::daemon::log {

namespace {

std::mutex g_mutex;
Level g_min = Level::info;

struct CauseWindow {
  std::chrono::steady_clock::time_point start;
  int sent = 0;
  std::uint64_t suppressed = 0;
};
std::map<std::string, CauseWindow, std::less<>>& causes() {
  static std::map<std::string, CauseWindow, std::less<>> m;
  return m;
}

void emit_locked(Level level, std::string_view message) noexcept {
  if (static_cast<int>(level) > static_cast<int>(g_min)) return;
  std::string line;
  try {
    line.reserve(message.size() + 5);
    line += '<';
    line += static_cast<char>('0' + static_cast<int>(level));
    line += '>';
    line += message;
    line += '\n';
  } catch (...) {
    return;
  }
  // One write() per line so that lines from threads never interleave.
  ssize_t unused = ::write(STDERR_FILENO, line.data(), line.size());
  (void)unused;
}

}  // namespace

void set_min_level(Level level) noexcept {
  std::lock_guard lock(g_mutex);
  g_min = level;
}

void write(Level level, std::string_view message) noexcept {
  std::lock_guard lock(g_mutex);
  emit_locked(level, message);
}

void limited(Level level, std::string_view cause, std::string_view message, int burst, double window_s) noexcept {
  try {
    std::lock_guard lock(g_mutex);
    const auto now = std::chrono::steady_clock::now();
    auto it = causes().find(cause);
    if (it == causes().end()) it = causes().emplace(std::string(cause), CauseWindow{now, 0, 0}).first;
    CauseWindow& w = it->second;
    if (std::chrono::duration<double>(now - w.start).count() >= window_s) {
      if (w.suppressed > 0) {
        emit_locked(level, std::string(cause) + ": " + std::to_string(w.suppressed) +
                               " more messages suppressed in the last " +
                               std::to_string(static_cast<int>(window_s)) + " s");
      }
      w = CauseWindow{now, 0, 0};
    }
    if (w.sent < burst) {
      ++w.sent;
      emit_locked(level, message);
      if (w.sent == burst)
        emit_locked(level, std::string(cause) + ": further messages of this kind are counted, not logged, for " +
                               std::to_string(static_cast<int>(window_s)) + " s");
    } else {
      ++w.suppressed;
    }
  } catch (...) {
  }
}

}  // namespace mwd::daemon::log
