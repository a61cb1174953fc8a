#include "text/json_writer.hpp"

namespace mwd::text {

JsonWriter& JsonWriter::field(std::string_view key, std::uint64_t v) noexcept {
  name(key);
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  raw({tmp, static_cast<std::size_t>(r.ptr - tmp)});
  return *this;
}

void JsonWriter::integer(std::int64_t v) noexcept {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  raw({tmp, static_cast<std::size_t>(r.ptr - tmp)});
}

namespace {

constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
constexpr std::uint64_t kPow10u[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

// Fixed-point formatting of v with `decimals` places by integer arithmetic:
// s = v * 10^decimals is computed with one rounding (relative error at most
// 2^-53), so unless s lies within that error of a .5 boundary, rounding s
// gives the same digits as std::to_chars(fixed) on the exact value. Near a
// boundary (or for large values) it returns 0 and the caller uses to_chars.
// Writes at most 32 bytes.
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
  if (s < 0 && r != 0) *p++ = '-';  // a value that rounds to zero has no sign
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

void JsonWriter::number(double v, int decimals) noexcept {
  if (!std::isfinite(v)) {
    raw("null");
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0.0000"
  char tmp[64];
  if (const std::size_t n = fast_fixed(v, decimals, tmp)) {
    raw({tmp, n});
    return;
  }
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) {
    raw("null");
    return;
  }
  std::string_view s(tmp, static_cast<std::size_t>(r.ptr - tmp));
  // A value that rounds to zero keeps no sign either.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos) s.remove_prefix(1);
  raw(s);
}

void JsonWriter::string(std::string_view s) noexcept {
  static constexpr char kHex[] = "0123456789abcdef";
  // Keys and most values need no escaping: one copy.
  bool plain = cap_ - len_ >= s.size() + 2;
  for (std::size_t i = 0; plain && i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    plain = c != '"' && c != '\\' && c >= 0x20;
  }
  if (plain) {
    buf_[len_] = '"';
    std::memcpy(buf_ + len_ + 1, s.data(), s.size());
    buf_[len_ + 1 + s.size()] = '"';
    len_ += s.size() + 2;
    return;
  }
  put('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      put('\\');
      put(ch);
    } else if (c < 0x20) {
      put('\\');
      put('u');
      put('0');
      put('0');
      put(kHex[c >> 4]);
      put(kHex[c & 15]);
    } else {
      put(ch);
    }
  }
  put('"');
}

}  // namespace mwd::text
