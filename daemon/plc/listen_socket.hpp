// The Modbus-TCP listening socket: the one systemd hands over with
// FileDescriptorName=plc (socket activation, e.g. port 502), else a socket
// bound to the configured address.
#pragma once

#include <cstdint>
#include <string>

namespace mwd::daemon::plc {

struct ListenSocket {
  int fd = -1;
  bool inherited = false;   // from systemd
  std::string description;  // "127.0.0.1:1502" or "systemd socket 'plc'"
};

// The inherited fd named "plc", or -1. Leaves LISTEN_FDS in place for others.
int inherited_plc_socket() noexcept;

// Throws std::runtime_error with the address and reason.
ListenSocket open_listen_socket(const std::string& bind, std::uint16_t port);

std::uint16_t local_port(int fd) noexcept;

}  // namespace mwd::daemon::plc
