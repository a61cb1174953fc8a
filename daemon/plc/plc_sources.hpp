// Where the PLC server takes its data from: set by the daemon, faked by tests.
#pragma once

#include <cstdint>
#include <functional>

#include "daemon/base/snapshot.hpp"

namespace mwd::daemon::plc {

struct PlcSources {
  std::function<Snapshot()> snapshot;         // one consistent copy (SnapshotCell::read)
  std::function<bool()> link_up;              // the tool link is up
  std::function<std::int64_t()> now_mono_ns;  // CLOCK_MONOTONIC, as Snapshot::mono_ns
};

}  // namespace mwd::daemon::plc
