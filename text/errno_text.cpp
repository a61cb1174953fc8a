#include "text/errno_text.hpp"

#include <cstring>

namespace mwd::text {

namespace {

// strerror_r is the GNU one (returns the text, maybe not in buf) under
// _GNU_SOURCE, which g++ defines, and the XSI one (fills buf, returns 0)
// elsewhere: overloads take either result.
[[maybe_unused]] const char* text_of(const char* gnu_result, const char*) noexcept { return gnu_result; }
[[maybe_unused]] const char* text_of(int xsi_result, const char* buf) noexcept {
  return xsi_result == 0 ? buf : "Unknown error";
}

}  // namespace

std::string errno_text(int error_number) {
  char buf[256];
  buf[0] = '\0';
  return text_of(::strerror_r(error_number, buf, sizeof buf), buf);
}

std::string errno_text(std::string_view what, std::string_view path, int error_number) {
  std::string s;
  s.reserve(what.size() + path.size() + 48);
  s.append(what).append(" ").append(path).append(": ").append(errno_text(error_number));
  return s;
}

}  // namespace mwd::text
