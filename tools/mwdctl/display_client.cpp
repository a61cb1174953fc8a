#include "tools/mwdctl/display_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "text/errno_text.hpp"

namespace mwd::tools {

DisplayClient::DisplayClient(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) throw DisplayClientError("socket path too long: " + path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw DisplayClientError(std::string("socket: ") + text::errno_text(errno));
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    std::string hint;
    if (e == ENOENT || e == ECONNREFUSED) hint = " (is mwdd running? systemctl status mwdd)";
    if (e == EACCES) hint = " (is your user in the mwdd group?)";
    throw DisplayClientError("cannot connect to " + path + ": " + text::errno_text(e) + hint);
  }
}

DisplayClient::~DisplayClient() {
  if (fd_ >= 0) ::close(fd_);
}

void DisplayClient::send_line(const std::string& json) {
  const std::string line = json + "\n";
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::send(fd_, line.data() + done, line.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw DisplayClientError(std::string("send: ") + text::errno_text(errno));
    done += static_cast<std::size_t>(n);
  }
}

std::optional<nlohmann::json> DisplayClient::next(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const std::size_t nl = buf_.find('\n');
    if (nl != std::string::npos) {
      const std::string line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_discarded() && j.is_object()) return j;
      continue;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) return std::nullopt;
    char tmp[65536];
    const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
    if (n == 0) throw DisplayClientError("mwdd closed the connection");
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw DisplayClientError(std::string("recv: ") + text::errno_text(errno));
    }
    buf_.append(tmp, static_cast<std::size_t>(n));
  }
}

}  // namespace mwd::tools
