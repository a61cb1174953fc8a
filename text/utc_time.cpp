#include "text/utc_time.hpp"

#include <chrono>

namespace mwd::text {

namespace {

char* digits(char* p, std::int64_t v, int width) noexcept {
  for (int i = width - 1; i >= 0; --i) {
    p[i] = static_cast<char>('0' + v % 10);
    v /= 10;
  }
  return p + width;
}

}  // namespace

std::size_t format_utc_time(std::int64_t utc_ns, UtcForm form, char* out) noexcept {
  // Integer floor divisions: std::chrono::floor<days> on a nanosecond
  // time_point would overflow near the ends of the int64 range.
  constexpr std::int64_t kNsPerS = 1'000'000'000;
  constexpr std::int64_t kSPerDay = 86'400;
  std::int64_t s = utc_ns / kNsPerS;
  std::int64_t ns = utc_ns % kNsPerS;
  if (ns < 0) {
    ns += kNsPerS;
    --s;
  }
  std::int64_t day = s / kSPerDay;
  std::int64_t s_of_day = s % kSPerDay;
  if (s_of_day < 0) {
    s_of_day += kSPerDay;
    --day;
  }
  const std::chrono::year_month_day ymd{std::chrono::sys_days{std::chrono::days{day}}};
  const bool compact = form == UtcForm::compact_seconds;
  char* p = out;
  p = digits(p, static_cast<int>(ymd.year()), 4);
  if (!compact) *p++ = '-';
  p = digits(p, static_cast<unsigned>(ymd.month()), 2);
  if (!compact) *p++ = '-';
  p = digits(p, static_cast<unsigned>(ymd.day()), 2);
  *p++ = form == UtcForm::spaced_seconds ? ' ' : 'T';
  p = digits(p, s_of_day / 3600, 2);
  if (!compact) *p++ = ':';
  p = digits(p, s_of_day / 60 % 60, 2);
  if (!compact) *p++ = ':';
  p = digits(p, s_of_day % 60, 2);
  if (form == UtcForm::iso_milli) {
    *p++ = '.';
    p = digits(p, ns / 1'000'000, 3);
  } else if (form == UtcForm::iso_micro) {
    *p++ = '.';
    p = digits(p, ns / 1'000, 6);
  }
  *p++ = 'Z';
  *p = '\0';
  return static_cast<std::size_t>(p - out);
}

std::string utc_time_text(std::int64_t utc_ns, UtcForm form) {
  char buf[kUtcTextMax];
  return std::string(buf, format_utc_time(utc_ns, form, buf));
}

namespace {
// n digits at `at`, as a number; false if any is not a digit.
bool utc_digits(std::string_view t, std::size_t at, std::size_t n, int& v) noexcept {
  if (at + n > t.size()) return false;
  v = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (t[i] < '0' || t[i] > '9') return false;
    v = v * 10 + (t[i] - '0');
  }
  return true;
}
}  // namespace

std::optional<std::int64_t> parse_utc_time(std::string_view t) noexcept {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
  if (t.size() < 20 || !utc_digits(t, 0, 4, y) || t[4] != '-' || !utc_digits(t, 5, 2, mo) || t[7] != '-' ||
      !utc_digits(t, 8, 2, d) || (t[10] != 'T' && t[10] != 't') || !utc_digits(t, 11, 2, h) || t[13] != ':' ||
      !utc_digits(t, 14, 2, mi) || t[16] != ':' || !utc_digits(t, 17, 2, s))
    return std::nullopt;
  std::size_t i = 19;
  std::int64_t fraction_ns = 0;
  if (i < t.size() && t[i] == '.') {
    ++i;
    std::size_t n = 0;
    for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i, ++n)
      if (n < 9) fraction_ns = fraction_ns * 10 + (t[i] - '0');
    if (n == 0) return std::nullopt;
    for (; n < 9; ++n) fraction_ns *= 10;
  }
  const std::string_view zone = t.substr(i);
  if (zone != "Z" && zone != "z" && zone != "+00:00") return std::nullopt;
  const std::chrono::year_month_day date{std::chrono::year{y}, std::chrono::month{static_cast<unsigned>(mo)},
                                         std::chrono::day{static_cast<unsigned>(d)}};
  if (!date.ok() || h > 23 || mi > 59 || s > 60) return std::nullopt;
  const auto days = static_cast<std::int64_t>(std::chrono::sys_days(date).time_since_epoch().count());
  // A date outside 1677..2262 does not fit the int64 of ns: checked, not wrapped.
  // Before 1970 the fraction is taken from the next whole second, so that
  // the earliest representable times do not overflow on the way.
  std::int64_t seconds = days * 86400 + h * 3600 + mi * 60 + s;
  if (seconds < 0 && fraction_ns > 0) {
    ++seconds;
    fraction_ns -= 1'000'000'000;
  }
  std::int64_t ns = 0;
  if (__builtin_mul_overflow(seconds, std::int64_t{1'000'000'000}, &ns) || __builtin_add_overflow(ns, fraction_ns, &ns))
    return std::nullopt;
  return ns;
}

}  // namespace mwd::text
