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

}  // namespace mwd::text
