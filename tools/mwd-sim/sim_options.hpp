// What every mwd-sim link runner gets: the tool model and run settings
// parsed from the common options, and the link's own arguments.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "sim/tool_model.hpp"

namespace mwd::sim {

struct SimOptions {
  ToolModelConfig model;
  double duration_s = 0.0;  // 0: run until SIGINT/SIGTERM
  std::string truth_log;    // CSV of every sample sent, with its truth ("" = none)
  std::string stand_file;   // stand mode: the position file (stand_pose.hpp); "" = none
};

// Set by SIGINT/SIGTERM; runners poll it and return 0 when set.
extern std::atomic<bool> g_stop;

// Link runners: parse their own arguments (throwing std::invalid_argument on
// an unknown or bad one) and run until stopped or duration_s. Return the exit code.
int run_can_tool(const SimOptions& options, const std::vector<std::string>& link_args);
int run_rtu_tool(const SimOptions& options, const std::vector<std::string>& link_args);

}  // namespace mwd::sim
