#include "survey_log/log_id.hpp"

#include <sys/random.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "text/errno_text.hpp"

namespace mwd::survey_log {

namespace {
// Where the dashes go in 8-4-4-4-12.
constexpr bool dash_at(std::size_t i) { return i == 8 || i == 13 || i == 18 || i == 23; }
}  // namespace

std::string log_id_from_bytes(std::span<const std::uint8_t, 16> bytes) {
  std::array<std::uint8_t, 16> b{};
  std::memcpy(b.data(), bytes.data(), b.size());
  b[6] = static_cast<std::uint8_t>((b[6] & 0x0Fu) | 0x40u);  // version 4
  b[8] = static_cast<std::uint8_t>((b[8] & 0x3Fu) | 0x80u);  // variant 10xx
  constexpr const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(kLogIdLength);
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) out += '-';
    out += kHex[b[i] >> 4];
    out += kHex[b[i] & 0x0Fu];
  }
  return out;
}

bool make_log_id(std::string& id, std::string& error) {
  std::array<std::uint8_t, 16> bytes{};
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::getrandom(bytes.data() + got, bytes.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = std::string("cannot make a survey log id: getrandom: ") + text::errno_text(n < 0 ? errno : EIO);
      return false;
    }
    got += static_cast<std::size_t>(n);
  }
  id = log_id_from_bytes(bytes);
  return true;
}

bool is_log_id(std::string_view t) noexcept {
  if (t.size() != kLogIdLength) return false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (dash_at(i)) {
      if (c != '-') return false;
    } else if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      return false;
    }
  }
  return t[14] == '4' && (t[19] == '8' || t[19] == '9' || t[19] == 'a' || t[19] == 'b');
}

}  // namespace mwd::survey_log
