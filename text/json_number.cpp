#include "text/json_number.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace mwd::text {

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
constexpr std::uint64_t kPow10u[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

std::size_t write_null(char* out) noexcept {
  std::memcpy(out, "null", 4);
  return 4;
}

// Fixed-point formatting of v with `decimals` places by integer arithmetic:
// s = v * 10^decimals is computed with one rounding (relative error at most
// 2^-53), so unless s lies within that error of a .5 boundary, rounding s
// gives the same digits as std::to_chars(fixed) on the exact value. Near a
// boundary (or for large values) it returns 0 and the caller uses to_chars.
// Writes at most 32 bytes; a negative value keeps its '-' even when it
// rounds to zero (the caller applies the rule for that).
std::size_t fast_fixed(double v, int decimals, char* out) noexcept {
  if (decimals < 0 || decimals > 9) return 0;
  const double s = v * kPow10[decimals];
  const double a = std::fabs(s);
  if (!(a < 1099511627776.0)) return 0;  // 2^40: keeps the error bound far below one unit
  const double whole = std::floor(a);
  const double frac = a - whole;  // exact (Sterbenz)
  if (std::fabs(frac - 0.5) <= a * 0x1p-51 + 0x1p-60) return 0;
  const auto r = static_cast<std::uint64_t>(whole) + (frac > 0.5 ? 1u : 0u);
  char* p = out;
  if (s < 0) *p++ = '-';
  const std::uint64_t ip = r / kPow10u[decimals];
  std::uint64_t fp = r % kPow10u[decimals];
  char tmp[24];
  int n = 0;
  std::uint64_t x = ip;
  do {
    tmp[n++] = static_cast<char>('0' + x % 10);
    x /= 10;
  } while (x);
  while (n) *p++ = tmp[--n];
  if (decimals > 0) {
    *p++ = '.';
    for (int i = decimals - 1; i >= 0; --i) {
      p[i] = static_cast<char>('0' + fp % 10);
      fp /= 10;
    }
    p += decimals;
  }
  return static_cast<std::size_t>(p - out);
}

}  // namespace

std::string_view drop_sign_of_rounded_zero(std::string_view fixed) noexcept {
  if (!fixed.empty() && fixed.front() == '-' && fixed.find_first_not_of("0.", 1) == std::string_view::npos)
    fixed.remove_prefix(1);
  return fixed;
}

std::size_t format_json_fixed(double v, int decimals, char* out) noexcept {
  if (!std::isfinite(v)) return write_null(out);
  std::size_t n = fast_fixed(v, decimals, out);
  if (n == 0) {
    const auto r = std::to_chars(out, out + kJsonNumberMax, v, std::chars_format::fixed, decimals);
    if (r.ec != std::errc{}) return write_null(out);
    n = static_cast<std::size_t>(r.ptr - out);
  }
  const std::string_view text = drop_sign_of_rounded_zero({out, n});
  if (text.size() != n) std::memmove(out, out + 1, text.size());
  return text.size();
}

std::size_t format_json_shortest(double v, char* out) noexcept {
  if (!std::isfinite(v)) return write_null(out);
  char* p = out;
  if (std::signbit(v)) {
    *p++ = '-';
    v = -v;
  }
  if (v == 0.0) {
    std::memcpy(p, "0.0", 3);
    return static_cast<std::size_t>(p + 3 - out);
  }
  // The shortest round-trip digits, as d.ddde+XX.
  char sci[32];
  const auto r = std::to_chars(sci, sci + sizeof sci, v, std::chars_format::scientific);
  const char* e = static_cast<const char*>(std::memchr(sci, 'e', static_cast<std::size_t>(r.ptr - sci)));
  char digits[20];
  int k = 0;
  for (const char* c = sci; c < e; ++c)
    if (*c != '.') digits[k++] = *c;
  int exp10 = 0;
  std::from_chars(e + (e[1] == '+' ? 2 : 1), r.ptr, exp10);
  const int point = exp10 + 1;  // where the point goes, counted from the first digit
  auto put_digits = [&p, &digits](int from, int to) {
    std::memcpy(p, digits + from, static_cast<std::size_t>(to - from));
    p += to - from;
  };
  if (k <= point && point <= 15) {  // a whole number: 1200.0
    put_digits(0, k);
    std::memset(p, '0', static_cast<std::size_t>(point - k));
    p += point - k;
    *p++ = '.';
    *p++ = '0';
  } else if (0 < point && point <= 15) {  // 12.34
    put_digits(0, point);
    *p++ = '.';
    put_digits(point, k);
  } else if (-4 < point && point <= 0) {  // 0.001234
    *p++ = '0';
    *p++ = '.';
    std::memset(p, '0', static_cast<std::size_t>(-point));
    p += -point;
    put_digits(0, k);
  } else {  // 1.234e-05, 1e+16
    put_digits(0, 1);
    if (k > 1) {
      *p++ = '.';
      put_digits(1, k);
    }
    *p++ = 'e';
    int x = point - 1;
    *p++ = x < 0 ? '-' : '+';
    if (x < 0) x = -x;
    if (x >= 100) *p++ = static_cast<char>('0' + x / 100);
    *p++ = static_cast<char>('0' + x / 10 % 10);
    *p++ = static_cast<char>('0' + x % 10);
  }
  return static_cast<std::size_t>(p - out);
}

}  // namespace mwd::text
