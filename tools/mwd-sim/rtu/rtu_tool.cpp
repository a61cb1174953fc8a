#include <iostream>
#include "tools/mwd-sim/sim_options.hpp"
namespace mwd::sim {
int run_rtu_tool(const SimOptions&, const std::vector<std::string>&) {
  std::cerr << "mwd-sim: the rtu link is being written\n";
  return 1;
}
}  // namespace mwd::sim
