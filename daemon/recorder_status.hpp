// What STATUS says about mwdd's recording (daemon/recorder.hpp).
#pragma once

#include <cstdint>
#include <string>

namespace mwd::daemon {

struct RecorderStatus {
  bool enabled = false;
  bool recording = false;  // a file is open and being written
  std::string directory;
  std::string file;             // the current file
  std::uint64_t files = 0;      // files in the set
  std::uint64_t set_bytes = 0;  // the set's size on disk
  std::uint64_t records = 0;    // records written since start
  std::uint64_t lost = 0;       // records that never reached a file
  std::uint64_t write_errors = 0;
  std::string error;  // why recording is stopped, when it is
};

}  // namespace mwd::daemon
