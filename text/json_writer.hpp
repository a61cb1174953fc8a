// A minimal JSON object writer into a fixed buffer, for the hot output path
// (one SURVEY line per frame): no allocation, std::to_chars for numbers.
// Overflow is sticky: ok() turns false and the line is not sent.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace mwd::text {

class JsonWriter {
 public:
  JsonWriter(char* buf, std::size_t cap) noexcept : buf_(buf), cap_(cap) {}

  JsonWriter& begin() noexcept { return put('{'), first_ = true, *this; }
  JsonWriter& end() noexcept { return put('}'), first_ = false, *this; }
  // A nested object under key; close it with end().
  JsonWriter& object(std::string_view key) noexcept { return name(key), put('{'), first_ = true, *this; }

  JsonWriter& field(std::string_view key, std::string_view s) noexcept { return name(key), string(s), *this; }
  JsonWriter& field(std::string_view key, const char* s) noexcept { return field(key, std::string_view(s)); }
  JsonWriter& field(std::string_view key, bool b) noexcept { return name(key), raw(b ? "true" : "false"), *this; }
  JsonWriter& field(std::string_view key, std::int64_t v) noexcept { return name(key), integer(v), *this; }
  JsonWriter& field(std::string_view key, std::uint64_t v) noexcept;
  JsonWriter& field(std::string_view key, int v) noexcept { return field(key, static_cast<std::int64_t>(v)); }
  // Fixed-point number with `decimals` places; NaN/inf become null.
  JsonWriter& field(std::string_view key, double v, int decimals) noexcept { return name(key), number(v, decimals), *this; }
  JsonWriter& null_field(std::string_view key) noexcept { return name(key), raw("null"), *this; }
  JsonWriter& raw_field(std::string_view key, std::string_view json) noexcept { return name(key), raw(json), *this; }

  // Finishes the line with '\n'; returns its length, or 0 on overflow.
  std::size_t finish_line() noexcept {
    put('\n');
    return ok_ ? len_ : 0;
  }
  bool ok() const noexcept { return ok_; }
  std::size_t size() const noexcept { return len_; }

 private:
  void put(char c) noexcept {
    if (len_ < cap_) buf_[len_++] = c;
    else ok_ = false;
  }
  void raw(std::string_view s) noexcept {
    if (cap_ - len_ < s.size()) {
      ok_ = false;
      return;
    }
    std::memcpy(buf_ + len_, s.data(), s.size());
    len_ += s.size();
  }
  void name(std::string_view key) noexcept {
    if (!first_) put(',');
    first_ = false;
    string(key);
    put(':');
  }
  void string(std::string_view s) noexcept;
  void integer(std::int64_t v) noexcept;
  void number(double v, int decimals) noexcept;

  char* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  bool first_ = true;
  bool ok_ = true;
};

}  // namespace mwd::text
