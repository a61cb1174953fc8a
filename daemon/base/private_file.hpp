// Reads a small secret (a token, a password) from a file that only the
// service may read: a regular file, not a symbolic link, with no group or
// other permission bits (systemd's credential directory gives exactly that).
// The secret's own rules (length, characters) are the caller's.
#pragma once

#include <string>

namespace mwd::daemon {

// The file's text with trailing '\r' and '\n' removed. Throws ConfigError
// naming `what` (e.g. "[auth] password file") and the path: unreadable, not
// a regular file, readable by others, or longer than max_bytes.
std::string read_private_file(const std::string& path, const std::string& what, std::size_t max_bytes = 4096);

// "$CREDENTIALS_DIRECTORY/<name>", or "" when systemd gave no credentials.
std::string credential_path(const char* name);

}  // namespace mwd::daemon
