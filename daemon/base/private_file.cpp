#include "daemon/base/private_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <new>
#include <utility>

#include "daemon/base/config_reader.hpp"
#include "daemon/base/small_file.hpp"
#include "text/errno_text.hpp"

namespace mwd::daemon {

std::string read_private_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  SmallFileOptions o;
  o.max_bytes = max_bytes;
  o.no_follow = true;
  o.regular_only = true;
  SmallFile file = read_small_file(path, o);
  if (file.status == SmallFileStatus::missing || file.status == SmallFileStatus::cannot_open)
    throw ConfigError(what + " " + path + ": " + text::errno_text(file.error_number));
  if (file.status == SmallFileStatus::not_regular) throw ConfigError(what + " " + path + ": not a regular file");
  // The mode is the opened file's (its descriptor's), checked before any
  // error of reading it, as a file that others may read is the worse news.
  if ((file.mode & 0077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", file.mode & 0777);
    throw ConfigError(what + " " + path + ": readable by others (mode " + mode +
                      "): make it 0600 or 0400, or give it through LoadCredential=");
  }
  switch (file.status) {
    case SmallFileStatus::cannot_read:
      throw ConfigError(what + " " + path + ": " + text::errno_text(file.error_number));
    case SmallFileStatus::too_long:
      throw ConfigError(what + " " + path + ": longer than " + std::to_string(max_bytes) + " bytes");
    case SmallFileStatus::no_memory: throw std::bad_alloc();
    default: break;
  }
  std::string& text = file.bytes;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return std::move(text);
}

std::string credential_path(const char* name) {
  const char* dir = std::getenv("CREDENTIALS_DIRECTORY");
  if (!dir || !*dir) return "";
  return std::string(dir) + "/" + name;
}

}  // namespace mwd::daemon
