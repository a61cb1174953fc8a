#include "text/json_writer.hpp"

#include <algorithm>
#include <charconv>

#include "text/json_number.hpp"

namespace mwd::text {

JsonWriter::JsonWriter(std::string& out) noexcept : buf_(nullptr), cap_(0), out_(&out) {
  // Write into the string's storage; it is cut to what was written at the
  // end. Resizing within the capacity allocates nothing.
  len_ = start_ = out.size();
  out.resize(out.capacity());
  buf_ = out.data();
  cap_ = out.size();
}

JsonWriter::~JsonWriter() {
  if (out_) out_->resize(len_);
}

bool JsonWriter::grow(std::size_t n) noexcept {
  if (!out_) {
    ok_ = false;
    return false;
  }
  try {
    out_->resize(std::max({cap_ * 2, len_ + n, std::size_t{256}}));
    out_->resize(out_->capacity());
  } catch (...) {  // out of memory
    ok_ = false;
    return false;
  }
  buf_ = out_->data();
  cap_ = out_->size();
  return true;
}

std::size_t JsonWriter::finish() noexcept {
  if (out_) {
    out_->resize(len_);
    out_ = nullptr;
  }
  cap_ = len_;  // a write after this overflows
  return ok_ ? len_ : 0;
}

void JsonWriter::value_start() noexcept {
  if (!first_) put(',');
  first_ = false;
  if (indent_ > 0 && depth_ > 0) new_line();
}

void JsonWriter::close(char bracket) noexcept {
  --depth_;
  // An empty object or array stays on one line: {} and [].
  if (indent_ > 0 && !first_) new_line();
  put(bracket);
  first_ = false;
}

void JsonWriter::new_line() noexcept {
  const std::size_t n = static_cast<std::size_t>(indent_) * static_cast<std::size_t>(depth_);
  put('\n');
  if (!room(n)) return;
  std::memset(buf_ + len_, ' ', n);
  len_ += n;
}

void JsonWriter::integer(std::int64_t v) noexcept {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  raw({tmp, static_cast<std::size_t>(r.ptr - tmp)});
}

void JsonWriter::unsigned_integer(std::uint64_t v) noexcept {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  raw({tmp, static_cast<std::size_t>(r.ptr - tmp)});
}

void JsonWriter::fixed(double v, int decimals) noexcept {
  char tmp[kJsonNumberMax];
  raw({tmp, format_json_fixed(v, decimals, tmp)});
}

void JsonWriter::shortest(double v) noexcept {
  char tmp[kJsonNumberMax];
  raw({tmp, format_json_shortest(v, tmp)});
}

void JsonWriter::put_json_string(std::string_view s) noexcept {
  static constexpr char kHex[] = "0123456789abcdef";
  // Keys and most values need no escaping: one copy.
  bool plain = room(s.size() + 2);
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
      const char escaped[] = {'\\', 'u', '0', '0', kHex[c >> 4], kHex[c & 15]};
      raw({escaped, sizeof escaped});
    } else {
      put(ch);
    }
  }
  put('"');
}

}  // namespace mwd::text
