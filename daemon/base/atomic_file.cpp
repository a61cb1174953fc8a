#include "daemon/base/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "text/errno_text.hpp"

namespace mwd::daemon {

bool write_file_atomically(const std::string& path, const std::string& content, std::string& error) {
  const std::string tmp = path + ".tmp";
  // On failure errno is left as the failing call set it (the clean-up does not change it).
  const auto fail = [&](const char* what, const std::string& target, int fd) {
    const int e = errno;
    error = text::errno_text(what, target, e);
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    errno = e;
    return false;
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return fail("cannot create", tmp, -1);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = ENOSPC;
    if (n <= 0) return fail("cannot write", tmp, fd);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("cannot fsync", tmp, fd);
  if (::close(fd) != 0) return fail("cannot close", tmp, -1);
  if (::rename(tmp.c_str(), path.c_str()) != 0) return fail("cannot rename to", path, -1);
  // The rename itself must reach the disk too.
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

}  // namespace mwd::daemon
