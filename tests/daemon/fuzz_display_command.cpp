// libFuzzer: any bytes from a display client give a command or a reason, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "daemon/display_command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto p = mwd::daemon::parse_display_command(std::string_view(reinterpret_cast<const char*>(data), size));
  if (!p.ok && p.error.empty()) __builtin_trap();  // every refusal has a reason
  return 0;
}
