// mwdd's top level: builds the pipeline and the I/O loop from the
// configuration, restores the saved fit, serves the display socket, answers
// signals and talks to systemd. main.cpp only parses the command line.
#pragma once

#include <memory>
#include <string>

#include "daemon/daemon_config.hpp"

namespace mwd::daemon {

inline constexpr const char* kRelease = MWD_RELEASE;  // the CMake project version

// Runs until SIGTERM/SIGINT. Returns the process exit code; throws
// std::runtime_error (or ConfigError) for start-up failures.
int run_daemon(const std::string& config_path, const DaemonConfig& config);

std::unique_ptr<drivers::ToolLink> make_link(const DaemonConfig& config);

}  // namespace mwd::daemon
