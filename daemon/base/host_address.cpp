#include "daemon/base/host_address.hpp"

#include <arpa/inet.h>

namespace mwd::daemon {

bool is_ip_literal(const std::string& s) {
  in_addr a4{};
  in6_addr a6{};
  return ::inet_pton(AF_INET, s.c_str(), &a4) == 1 || ::inet_pton(AF_INET6, s.c_str(), &a6) == 1;
}

bool is_host_name(const std::string& s) {
  if (s.empty() || s.size() > 253 || s.front() == '-' || s.front() == '.') return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '.'))
      return false;
  return true;
}

bool is_loopback_host(const std::string& s) {
  if (s == "localhost" || s == "::1") return true;
  in_addr a4{};
  return ::inet_pton(AF_INET, s.c_str(), &a4) == 1 && (ntohl(a4.s_addr) >> 24) == 127;
}

}  // namespace mwd::daemon
