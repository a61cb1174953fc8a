// The arguments of `mwd-sim can`: the interface, the node's identity and
// heartbeat, and the faults the tests inject.
#pragma once

#include <string>
#include <vector>

#include "drivers/can/can_config.hpp"

namespace mwd::sim {

struct CanToolOptions {
  drivers::can::CanLinkConfig link;  // interface, node id, identifiers, fd
  int heartbeat_ms = 1000;           // 0: send no heartbeats (a silent tool)
  bool send_tpdo2 = true;            // --no-tpdo2: the field half never comes
  int drop_tpdo2_every = 0;          // --drop-tpdo2-every N: omit every Nth TPDO2
  bool start_operational = false;    // --operational: skip the wait for NMT Start
  bool verbose = false;              // --verbose: log NMT changes and reconnects to stderr
};

// Throws std::invalid_argument for an unknown option or a bad value.
CanToolOptions parse_can_tool_options(const std::vector<std::string>& args);

extern const char* const kCanToolUsage;

}  // namespace mwd::sim
