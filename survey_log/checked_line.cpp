#include "survey_log/checked_line.hpp"

#include <cstdint>
#include <cstdio>

#include "core/crc32.hpp"

namespace mwd::survey_log {

namespace {

constexpr std::string_view kCrcKey = "\"crc32\":\"";
constexpr std::size_t kCrcHexDigits = 8;
// "crc32":"xxxxxxxx"}
constexpr std::size_t kCrcTailSize = kCrcKey.size() + kCrcHexDigits + 2;

// The checksum as written: 8 lower-case hex digits.
void crc_hex(std::uint32_t crc, char (&hex)[kCrcHexDigits]) {
  for (std::size_t i = 0; i < kCrcHexDigits; ++i) hex[i] = "0123456789abcdef"[(crc >> (28 - 4 * i)) & 0xFu];
}

bool parse_hex32(std::string_view hex, std::uint32_t& out) {
  if (hex.size() != kCrcHexDigits) return false;
  std::uint32_t v = 0;
  for (const char c : hex) {
    // Lower case only, as written: then every changed byte changes the value.
    unsigned d = 0;
    if (c >= '0' && c <= '9')
      d = static_cast<unsigned>(c - '0');
    else if (c >= 'a' && c <= 'f')
      d = static_cast<unsigned>(c - 'a' + 10);
    else
      return false;
    v = (v << 4) | d;
  }
  out = v;
  return true;
}

}  // namespace

void end_with_crc_member(text::JsonWriter& w) {
  char hex[kCrcHexDigits];
  crc_hex(crc32(w.written(), ","), hex);  // the ',' the writer puts before the member is covered too
  w.field("crc32", std::string_view(hex, kCrcHexDigits)).end();
}

void append_crc_member(std::string& out, std::size_t start) {
  char hex[kCrcHexDigits];
  crc_hex(crc32(std::string_view(out).substr(start)), hex);
  out += kCrcKey;
  out.append(hex, kCrcHexDigits);
  out += "\"}\n";
}

std::string check_crc_member(std::string_view line, std::string_view what) {
  if (line.size() < kCrcTailSize + 2) return "too short for a " + std::string(what);
  if (line.substr(line.size() - 2) != "\"}") return "does not end with the checksum member";
  const std::size_t key_at = line.size() - kCrcTailSize;
  if (line.substr(key_at, kCrcKey.size()) != kCrcKey) return "no checksum member at the end";
  std::uint32_t want = 0;
  if (!parse_hex32(line.substr(key_at + kCrcKey.size(), kCrcHexDigits), want))
    return "checksum is not 8 lower-case hex digits";
  const std::uint32_t got = crc32(line.substr(0, key_at));
  if (got != want) {
    char msg[64];
    std::snprintf(msg, sizeof msg, "checksum mismatch (stored %08x, computed %08x)", want, got);
    return msg;
  }
  return {};
}

}  // namespace mwd::survey_log
