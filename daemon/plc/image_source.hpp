// Builds the register image for one request: one snapshot copy, the link
// state and the clock read once, so every register in a reply is coherent.
#pragma once

#include "daemon/plc/plc_sources.hpp"
#include "daemon/plc/register_map.hpp"

namespace mwd::daemon::plc {

class ImageSource {
 public:
  ImageSource(const PlcSources& sources, const PlcMapConfig& config, const PlcCounters& counters)
      : sources_(sources), config_(config), counters_(counters) {}

  void build(RegisterImage& out) const {
    const Snapshot s = sources_.snapshot ? sources_.snapshot() : Snapshot{};
    const bool link = sources_.link_up && sources_.link_up();
    const std::int64_t now = sources_.now_mono_ns ? sources_.now_mono_ns() : 0;
    build_register_image({s, link, now, counters_}, config_, out);
  }

 private:
  const PlcSources& sources_;
  const PlcMapConfig& config_;
  const PlcCounters& counters_;
};

}  // namespace mwd::daemon::plc
