#include "daemon/state_directory.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace mwd::daemon {

bool ensure_directory(const std::string& path, std::string& error) {
  for (std::size_t i = 1; i <= path.size(); ++i) {
    if (i != path.size() && path[i] != '/') continue;
    const std::string partial = path.substr(0, i);
    if (::mkdir(partial.c_str(), 0750) == 0 || errno == EEXIST) continue;
    error = "cannot create state directory " + partial + ": " + std::strerror(errno);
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
