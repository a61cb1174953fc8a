#include "core/calibration.hpp"

#include <stdexcept>

namespace mwd {

AxisMap AxisMap::parse(const std::array<std::string_view, 3>& spec) {
  static constexpr std::array<char, 3> kToolAxis{'x', 'y', 'z'};
  AxisMap map;
  std::array<bool, 3> used{false, false, false};
  for (std::size_t i = 0; i < 3; ++i) {
    std::string_view s = spec[i];
    const std::string where =
        "axis map entry for tool " + std::string(1, kToolAxis[i]) + " (\"" + std::string(s) + "\")";
    double sign = 1.0;
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
      sign = s.front() == '-' ? -1.0 : 1.0;
      s.remove_prefix(1);
    }
    if (s.size() != 1 || (s[0] != 'x' && s[0] != 'y' && s[0] != 'z' && s[0] != 'X' && s[0] != 'Y' && s[0] != 'Z')) {
      throw std::invalid_argument(where + ": expected a sensor axis such as \"+x\" or \"-z\"");
    }
    const int source = (s[0] | 0x20) - 'x';
    if (used[source]) {
      throw std::invalid_argument(where + ": sensor axis " + std::string(1, char(s[0] | 0x20)) +
                                  " is already used by another tool axis");
    }
    used[source] = true;
    map.source_[i] = source;
    map.sign_[i] = sign;
  }
  return map;
}

std::string AxisMap::to_string() const {
  std::string out = "[";
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) out += ", ";
    out += sign_[i] < 0 ? '-' : '+';
    out += static_cast<char>('x' + source_[i]);
  }
  return out + "]";
}

}  // namespace mwd
