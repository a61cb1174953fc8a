#include "daemon/plc/listen_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "text/errno_text.hpp"

namespace mwd::daemon::plc {

int inherited_plc_socket() noexcept {
  char** names = nullptr;
  const int n = sd_listen_fds_with_names(0, &names);
  int found = -1;
  for (int i = 0; i < n; ++i) {
    const int fd = SD_LISTEN_FDS_START + i;
    if (names && names[i] && std::strcmp(names[i], "plc") == 0 && sd_is_socket(fd, AF_UNSPEC, SOCK_STREAM, 1) > 0)
      found = fd;
  }
  if (names) {
    for (int i = 0; i < n; ++i) std::free(names[i]);
    std::free(names);
  }
  if (found >= 0) {
    ::fcntl(found, F_SETFD, FD_CLOEXEC);
    ::fcntl(found, F_SETFL, ::fcntl(found, F_GETFL) | O_NONBLOCK);
  }
  return found;
}

ListenSocket open_listen_socket(const std::string& bind, std::uint16_t port) {
  sockaddr_storage addr{};
  socklen_t len = 0;
  int family = AF_INET;
  auto* v4 = reinterpret_cast<sockaddr_in*>(&addr);
  auto* v6 = reinterpret_cast<sockaddr_in6*>(&addr);
  if (::inet_pton(AF_INET, bind.c_str(), &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons(port);
    len = sizeof *v4;
  } else if (::inet_pton(AF_INET6, bind.c_str(), &v6->sin6_addr) == 1) {
    family = AF_INET6;
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons(port);
    len = sizeof *v6;
  } else {
    throw std::runtime_error("plc.bind: not a numeric address: " + bind);
  }
  const std::string where = (family == AF_INET6 ? "[" + bind + "]" : bind) + ":" + std::to_string(port);
  const int fd = ::socket(family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error("PLC socket: " + std::string(text::errno_text(errno)));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), len) != 0 || ::listen(fd, 64) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot listen for PLCs on " + where + ": " + text::errno_text(e) +
                             (port < 1024 && e == EACCES ? " (use the systemd socket unit for ports below 1024)" : ""));
  }
  return {fd, false, where};
}

std::uint16_t local_port(int fd) noexcept {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  if (addr.ss_family == AF_INET) return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return 0;
}

}  // namespace mwd::daemon::plc
