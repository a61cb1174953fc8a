#include "daemon/base/small_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <new>

#include "text/errno_text.hpp"

namespace mwd::daemon {

namespace {

constexpr std::size_t kReadChunk = 65536;

// Reads all of fd into r.bytes, stopping once it holds more than max_bytes.
void read_all(int fd, const std::string& path, std::size_t max_bytes, SmallFile& r) {
  std::size_t used = 0;
  for (;;) {
    // Room for one byte past max_bytes, so that a longer file is seen to be one.
    const std::size_t room = max_bytes - used;
    const std::size_t want = room >= kReadChunk ? kReadChunk : room + 1;
    r.bytes.resize(used + want);
    const ssize_t n = ::read(fd, r.bytes.data() + used, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      r.error_number = errno;
      r.bytes.clear();
      r.status = SmallFileStatus::cannot_read;
      r.error = "cannot read " + path + ": " + text::errno_text(r.error_number);
      return;
    }
    used += static_cast<std::size_t>(n);
    r.bytes.resize(used);
    if (used > max_bytes) {
      r.bytes.clear();
      r.status = SmallFileStatus::too_long;
      r.error = path + ": longer than " + std::to_string(max_bytes) + " bytes";
      return;
    }
    if (n == 0) return;
  }
}

}  // namespace

SmallFile read_small_file(const std::string& path, const SmallFileOptions& options) noexcept {
  SmallFile r;
  int fd = -1;
  try {
    // With regular_only, O_NONBLOCK keeps open() of a FIFO from waiting for a writer.
    fd = ::open(path.c_str(),
                O_RDONLY | O_CLOEXEC | (options.no_follow ? O_NOFOLLOW : 0) | (options.regular_only ? O_NONBLOCK : 0));
    if (fd < 0) {
      r.error_number = errno;
      r.status = r.error_number == ENOENT ? SmallFileStatus::missing : SmallFileStatus::cannot_open;
      r.error = "cannot open " + path + ": " + text::errno_text(r.error_number);
      return r;
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0) r.mode = static_cast<unsigned>(st.st_mode);
    if (options.regular_only && !S_ISREG(st.st_mode)) {
      r.status = SmallFileStatus::not_regular;
      r.error = path + ": not a regular file";
    } else {
      if (S_ISREG(st.st_mode) && st.st_size > 0)
        r.bytes.reserve(std::min(static_cast<std::size_t>(st.st_size), options.max_bytes) + 1);
      read_all(fd, path, options.max_bytes, r);
    }
  } catch (const std::bad_alloc&) {
    r.bytes.clear();
    r.bytes.shrink_to_fit();
    r.status = SmallFileStatus::no_memory;
    try {
      r.error = "no memory to read " + path;
    } catch (const std::bad_alloc&) {
      r.error.clear();  // the status says it
    }
  }
  if (fd >= 0) ::close(fd);
  return r;
}

}  // namespace mwd::daemon
