// Command-line argument cursor shared by mwdctl's subcommands: strict
// number parsing, so "--order 3x" is an error and not 3.
#pragma once

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mwd::tools {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArgCursor {
 public:
  ArgCursor(int argc, char** argv) : argc_(argc), argv_(argv) {}
  bool done() const noexcept { return i_ >= argc_; }
  std::string_view next() { return argv_[i_++]; }
  std::string_view value(std::string_view option) {
    if (done()) throw UsageError(std::string(option) + " needs a value");
    return next();
  }
  double number(std::string_view option) {
    const std::string_view v = value(option);
    double d = 0.0;
    const char* first = v.data();
    if (!v.empty() && *first == '+') ++first;
    const auto [p, ec] = std::from_chars(first, v.data() + v.size(), d);
    if (v.empty() || ec != std::errc{} || p != v.data() + v.size() || !std::isfinite(d))
      throw UsageError(std::string(option) + ": '" + std::string(v) + "' is not a number");
    return d;
  }
  int integer(std::string_view option, int lo, int hi) {
    const std::string_view v = value(option);
    int n = 0;
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
    if (v.empty() || ec != std::errc{} || p != v.data() + v.size() || n < lo || n > hi)
      throw UsageError(std::string(option) + " must be a whole number from " + std::to_string(lo) + " to " +
                       std::to_string(hi) + ", got '" + std::string(v) + "'");
    return n;
  }

 private:
  int argc_;
  char** argv_;
  int i_ = 0;
};

}  // namespace mwd::tools
