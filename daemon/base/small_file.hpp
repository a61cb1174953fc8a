// Reading a whole file that is expected to be small (a configuration file,
// mwd-uplink's cursor, a secret, a survey log read by mwdctl) into memory,
// without exceptions: the result says what happened, the caller decides
// what it means (a missing cursor is a fresh start, a missing --wellpath
// file is an error) and may word its own message from the status and errno.
#pragma once

#include <cstddef>
#include <string>

namespace mwd::daemon {

enum class SmallFileStatus {
  ok,
  missing,      // open() failed with ENOENT
  cannot_open,  // open() failed otherwise (errno in error_number)
  not_regular,  // SmallFileOptions::regular_only, and it is not a regular file
  cannot_read,  // read() failed (errno in error_number)
  too_long,     // more than max_bytes
  no_memory,
};

struct SmallFileOptions {
  std::size_t max_bytes = 1 << 20;
  // O_NOFOLLOW: a symbolic link is refused (cannot_open, ELOOP).
  bool no_follow = false;
  // Refuse a FIFO, device or directory before reading from it (a FIFO
  // without a writer does not hold up the open()).
  bool regular_only = false;
};

struct SmallFile {
  SmallFileStatus status = SmallFileStatus::ok;
  std::string bytes;     // everything read, when ok
  int error_number = 0;  // errno of the failed open() or read()
  unsigned mode = 0;     // st_mode of the opened file (0 if open() failed)
  // When not ok: "cannot open PATH: REASON", "cannot read PATH: REASON",
  // "PATH: not a regular file", "PATH: longer than N bytes", ...
  std::string error;

  bool ok() const noexcept { return status == SmallFileStatus::ok; }
};

SmallFile read_small_file(const std::string& path, const SmallFileOptions& options = {}) noexcept;

}  // namespace mwd::daemon
