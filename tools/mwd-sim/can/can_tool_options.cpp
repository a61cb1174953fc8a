#include "tools/mwd-sim/can/can_tool_options.hpp"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace mwd::sim {

const char* const kCanToolUsage =
    "mwd-sim can --interface IF [--node N] [--heartbeat-ms MS] [--fd] [--temperature-channel] [--operational]\n"
    "            [--sync-id ID] [--nmt-id ID] [--tpdo1-id ID] [--tpdo2-id ID] [--heartbeat-id ID]\n"
    "            [--no-tpdo2] [--drop-tpdo2-every N] [--verbose]\n";

namespace {

long parse_integer(const std::string& option, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 0);  // base 0: 0x180 or 384
  if (v.empty() || *end != '\0' || errno != 0 || n < lo || n > hi)
    throw std::invalid_argument(option + " must be a whole number from " + std::to_string(lo) + " to " +
                                std::to_string(hi) + ", got '" + v + "'");
  return n;
}

}  // namespace

CanToolOptions parse_can_tool_options(const std::vector<std::string>& args) {
  CanToolOptions o;
  o.link.interface.clear();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    auto id = [&]() { return static_cast<std::uint32_t>(parse_integer(a, value(), 0, 0x7FF)); };
    if (a == "--interface")
      o.link.interface = value();
    else if (a == "--node")
      o.link.node_id = static_cast<int>(parse_integer(a, value(), 1, 127));
    else if (a == "--heartbeat-ms")
      o.heartbeat_ms = static_cast<int>(parse_integer(a, value(), 0, 600000));
    else if (a == "--fd")
      o.link.fd = true;
    else if (a == "--temperature-channel")
      o.link.temperature = true;  // the TPDOs' 8th bytes (docs/wire-can.md)
    else if (a == "--operational")
      o.start_operational = true;
    else if (a == "--sync-id")
      o.link.sync_id = id();
    else if (a == "--nmt-id")
      o.link.nmt_id = id();
    else if (a == "--tpdo1-id")
      o.link.tpdo1_id = id();
    else if (a == "--tpdo2-id")
      o.link.tpdo2_id = id();
    else if (a == "--heartbeat-id")
      o.link.heartbeat_id = id();
    else if (a == "--no-tpdo2")
      o.send_tpdo2 = false;
    else if (a == "--drop-tpdo2-every")
      o.drop_tpdo2_every = static_cast<int>(parse_integer(a, value(), 1, 1000000));
    else if (a == "--verbose")
      o.verbose = true;
    else
      throw std::invalid_argument("unknown option '" + a + "'\n" + kCanToolUsage);
  }
  if (o.link.interface.empty()) throw std::invalid_argument(std::string("--interface is required\n") + kCanToolUsage);
  o.link.validate();
  return o;
}

}  // namespace mwd::sim
