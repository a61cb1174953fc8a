// Replaces a small file so that a crash or a power cut leaves either the old
// content or the new, never a mix: written to PATH.tmp, fsynced, renamed
// over PATH, and the directory fsynced.
#pragma once

#include <string>

namespace mwd::daemon {

// False with `error` set (and errno as the failing call left it).
bool write_file_atomically(const std::string& path, const std::string& content, std::string& error);

}  // namespace mwd::daemon
