#include "daemon/state_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include "text/errno_text.hpp"

namespace mwd::daemon {

bool ensure_directory(const std::string& path, std::string& error) {
  for (std::size_t i = 1; i <= path.size(); ++i) {
    if (i != path.size() && path[i] != '/') continue;
    const std::string partial = path.substr(0, i);
    if (::mkdir(partial.c_str(), 0750) == 0) {
      // The new entry must survive a power cut like the files put into it.
      const std::size_t slash = partial.rfind('/');
      const std::string parent = slash == 0 ? "/" : (slash == std::string::npos ? "." : partial.substr(0, slash));
      const int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
      }
      continue;
    }
    if (errno == EEXIST) continue;
    error = "cannot create state directory " + partial + ": " + text::errno_text(errno);
    return false;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    error = "state directory " + path + " is not a directory";
    return false;
  }
  return true;
}

}  // namespace mwd::daemon
