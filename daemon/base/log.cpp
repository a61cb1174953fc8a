#include "daemon/base/log.hpp"

#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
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

// One writev() per line, so that lines from threads never interleave, and
// nothing is allocated to put the priority prefix in front.
void emit_locked(Level level, std::string_view message) noexcept {
  if (static_cast<int>(level) > static_cast<int>(g_min)) return;
  char prefix[3] = {'<', static_cast<char>('0' + static_cast<int>(level)), '>'};
  char newline = '\n';
  iovec parts[3] = {{prefix, sizeof prefix}, {const_cast<char*>(message.data()), message.size()}, {&newline, 1}};
  ssize_t unused = ::writev(STDERR_FILENO, parts, 3);
  (void)unused;
}

template <typename... Args>
void emit_printf_locked(Level level, const char* format, Args... args) noexcept {
  char line[256];
  const int n = std::snprintf(line, sizeof line, format, args...);
  if (n > 0) emit_locked(level, std::string_view(line, std::min(static_cast<std::size_t>(n), sizeof line - 1)));
}

// Under g_mutex: whether a message of `cause` may be written now. Counts it
// otherwise, and writes the summary of a window that has ended. `last` says
// that this message ends the burst (the caller notes so after writing it).
bool admit_locked(Level level, std::string_view cause, int burst, double window_s, bool& last) {
  const auto now = std::chrono::steady_clock::now();
  auto it = causes().find(cause);
  if (it == causes().end()) it = causes().emplace(std::string(cause), CauseWindow{now, 0, 0}).first;  // once a cause
  CauseWindow& w = it->second;
  const int window = static_cast<int>(window_s);
  const int cause_len = static_cast<int>(cause.size());
  if (std::chrono::duration<double>(now - w.start).count() >= window_s) {
    if (w.suppressed > 0)
      emit_printf_locked(level, "%.*s: %llu more messages suppressed in the last %d s", cause_len, cause.data(),
                         static_cast<unsigned long long>(w.suppressed), window);
    w = CauseWindow{now, 0, 0};
  }
  if (w.sent >= burst) {
    ++w.suppressed;
    return false;
  }
  ++w.sent;
  last = w.sent == burst;
  return true;
}

void note_burst_end_locked(Level level, std::string_view cause, double window_s) noexcept {
  emit_printf_locked(level, "%.*s: further messages of this kind are counted, not logged, for %d s",
                     static_cast<int>(cause.size()), cause.data(), static_cast<int>(window_s));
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
    bool last = false;
    if (!admit_locked(level, cause, burst, window_s, last)) return;
    emit_locked(level, message);
    if (last) note_burst_end_locked(level, cause, window_s);
  } catch (...) {
  }
}

void limited_format(Level level, std::string_view cause, MessageFormat format, const void* ctx, int burst,
                    double window_s) noexcept {
  try {
    std::lock_guard lock(g_mutex);
    bool last = false;
    if (!admit_locked(level, cause, burst, window_s, last)) return;
    char message[512];
    const std::size_t n = format(ctx, message, sizeof message);
    if (n > 0) emit_locked(level, std::string_view(message, std::min(n, sizeof message - 1)));
    if (last) note_burst_end_locked(level, cause, window_s);
  } catch (...) {
  }
}

}  // namespace mwd::daemon::log
