// mwd-sim's stand mode (--stand FILE): the simulated tool is held as on a
// calibration stand, at the attitude and temperature the file gives, one
// line "INC_DEG AZI_DEG TF_DEG TEMP_C". Whoever plays the stand operator
// (a person, or a test) rewrites the file to move the stand; the runners
// look at it between samples and hold the model there (sim::ToolModel::hold).
#pragma once

#include <chrono>
#include <ctime>
#include <optional>
#include <string>

#include "sim/tool_model.hpp"

namespace mwd::sim {

struct StandPosition {
  Attitude attitude;
  double temperature_c = 25.0;
};

// "INC AZI TF TEMP" (blanks between, a trailing newline and # comments
// allowed); nothing when it is not four finite numbers in range.
std::optional<StandPosition> parse_stand_position(const std::string& text);

class StandPose {
 public:
  explicit StandPose(std::string path) : path_(std::move(path)) {}

  // Re-reads the file when it changed (looked at every 20 ms at most) and
  // holds the model at its position. A file that does not parse is reported
  // once on stderr and the last position is kept. Until the file first
  // parses, the tool is held level at 0/0/0 and 25 degC.
  void update(ToolModel& model);

 private:
  std::string path_;
  std::chrono::steady_clock::time_point next_look_{};
  std::timespec mtime_{};
  long long size_ = -1;
  bool held_ = false;
  std::string reported_;
};

}  // namespace mwd::sim
