#include "drivers/tool_link.hpp"

namespace mwd::drivers {

const char* to_string(LinkState s) noexcept {
  switch (s) {
    case LinkState::closed: return "closed";
    case LinkState::connecting: return "connecting";
    case LinkState::up: return "up";
    case LinkState::tool_offline: return "tool-offline";
    case LinkState::down: return "down";
  }
  return "unknown";
}

}  // namespace mwd::drivers
