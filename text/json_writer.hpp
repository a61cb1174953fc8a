// The one JSON writer of the tree: objects, arrays, escaped strings and
// numbers, written in order, into a fixed buffer (the daemon's output lines:
// no allocation) or appended to a std::string (records, documents).
//
// Numbers are written either with fixed decimals (json_number.hpp: the
// display protocol, the survey log) or as the shortest text that reads back
// as the same double (the saved fit). A non-finite number is written as null.
// Overflow of a fixed buffer, or memory running out, is sticky: ok() turns
// false and the caller drops what was written.
//
// Compact by default ({"a":1,"b":[2,3]}); pretty(n) puts each member and
// element on its own line, indented n spaces a level, with ": " after keys.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace mwd::text {

class JsonWriter {
 public:
  JsonWriter(char* buf, std::size_t cap) noexcept : buf_(buf), cap_(cap) {}
  // Appends to out (keeping what it holds); out holds exactly the text
  // written once finish() or finish_line() is called (which let go of out)
  // or the writer is destroyed.
  explicit JsonWriter(std::string& out) noexcept;
  ~JsonWriter();
  JsonWriter(const JsonWriter&) = delete;
  JsonWriter& operator=(const JsonWriter&) = delete;

  JsonWriter& pretty(int indent) noexcept { return indent_ = indent, *this; }

  // An object: the top-level one, or an element of an array. Close with end().
  JsonWriter& begin() noexcept { return value_start(), open('{'), *this; }
  JsonWriter& end() noexcept { return close('}'), *this; }
  // A nested object or array under key; close it with end() or end_array().
  JsonWriter& object(std::string_view key) noexcept { return name(key), open('{'), *this; }
  JsonWriter& array(std::string_view key) noexcept { return name(key), open('['), *this; }
  JsonWriter& end_array() noexcept { return close(']'), *this; }

  JsonWriter& field(std::string_view key, std::string_view s) noexcept { return name(key), put_json_string(s), *this; }
  JsonWriter& field(std::string_view key, const char* s) noexcept { return field(key, std::string_view(s)); }
  JsonWriter& field(std::string_view key, bool b) noexcept { return name(key), raw(b ? "true" : "false"), *this; }
  JsonWriter& field(std::string_view key, std::int64_t v) noexcept { return name(key), integer(v), *this; }
  JsonWriter& field(std::string_view key, std::uint64_t v) noexcept { return name(key), unsigned_integer(v), *this; }
  JsonWriter& field(std::string_view key, int v) noexcept { return field(key, static_cast<std::int64_t>(v)); }
  // Fixed-point number with `decimals` places.
  JsonWriter& field(std::string_view key, double v, int decimals) noexcept {
    return name(key), fixed(v, decimals), *this;
  }
  // The shortest number that reads back as exactly v.
  JsonWriter& exact_field(std::string_view key, double v) noexcept { return name(key), shortest(v), *this; }
  JsonWriter& null_field(std::string_view key) noexcept { return name(key), raw("null"), *this; }
  // json must be one JSON value already (a line of another writer, say).
  JsonWriter& raw_field(std::string_view key, std::string_view json) noexcept { return name(key), raw(json), *this; }

  // Elements of the array being written (an object element: begin() ... end()).
  JsonWriter& element(double v, int decimals) noexcept { return value_start(), fixed(v, decimals), *this; }
  JsonWriter& exact_element(double v) noexcept { return value_start(), shortest(v), *this; }
  JsonWriter& element(std::int64_t v) noexcept { return value_start(), integer(v), *this; }

  // Ends the text; returns its length (in string mode, of the whole string),
  // or 0 on overflow. Nothing can be written after it.
  std::size_t finish() noexcept;
  // Ends the text with '\n', as a line of the display protocol or the log.
  std::size_t finish_line() noexcept { return put('\n'), finish(); }
  bool ok() const noexcept { return ok_; }
  std::size_t size() const noexcept { return len_; }
  // What this writer has written so far (not what a string held before).
  std::string_view written() const noexcept { return {buf_ + start_, len_ - start_}; }

 private:
  // True when n more bytes fit; grows the string in string mode.
  bool room(std::size_t n) noexcept { return cap_ - len_ >= n || grow(n); }
  bool grow(std::size_t n) noexcept;
  void put(char c) noexcept {
    if (room(1)) buf_[len_++] = c;
  }
  void raw(std::string_view s) noexcept {
    if (!room(s.size())) return;
    std::memcpy(buf_ + len_, s.data(), s.size());
    len_ += s.size();
  }
  void value_start() noexcept;
  void name(std::string_view key) noexcept {
    value_start();
    put_json_string(key);
    put(':');
    if (indent_ > 0) put(' ');
  }
  void open(char bracket) noexcept {
    put(bracket);
    ++depth_;
    first_ = true;
  }
  void close(char bracket) noexcept;
  void new_line() noexcept;
  // The string escaper: '"' and '\\' escaped, control characters as \u00XX;
  // other bytes (UTF-8 included) as they are.
  void put_json_string(std::string_view s) noexcept;
  void integer(std::int64_t v) noexcept;
  void unsigned_integer(std::uint64_t v) noexcept;
  void fixed(double v, int decimals) noexcept;
  void shortest(double v) noexcept;

  char* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  std::size_t start_ = 0;
  std::string* out_ = nullptr;  // string mode
  int indent_ = 0;
  int depth_ = 0;
  bool first_ = true;
  bool ok_ = true;
};

}  // namespace mwd::text
