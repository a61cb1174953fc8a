#include <iostream>
#include "tools/mwd-sim/sim_options.hpp"
namespace mwd::sim {
int run_can_tool(const SimOptions&, const std::vector<std::string>&) {
  std::cerr << "mwd-sim: the can link is being written\n";
  return 1;
}
}  // namespace mwd::sim
