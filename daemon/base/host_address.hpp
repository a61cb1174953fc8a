// What a configuration may give as a host: an IPv4 or IPv6 literal, or a DNS
// name (letters, digits, '-' and '.'), and whether it is this machine.
// Shared by mwd-web ([web] bind, host_names) and mwd-uplink ([broker] host).
#pragma once

#include <string>

namespace mwd::daemon {

bool is_ip_literal(const std::string& s);
bool is_host_name(const std::string& s);
// 127.0.0.0/8, ::1 or "localhost".
bool is_loopback_host(const std::string& s);

}  // namespace mwd::daemon
