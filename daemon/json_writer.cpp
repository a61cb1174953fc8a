#include "daemon/json_writer.hpp"

namespace mwd::daemon {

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

void JsonWriter::number(double v, int decimals) noexcept {
  if (!std::isfinite(v)) {
    raw("null");
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0.0000"
  char tmp[64];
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

}  // namespace mwd::daemon
