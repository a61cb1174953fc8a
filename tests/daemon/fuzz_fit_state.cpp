// libFuzzer: any bytes in the state file give a fit or a reason, never a crash.
// Half the inputs get a valid checksum line appended, so the fuzzer also
// reaches the JSON validation behind the checksum.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "daemon/fit_state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string doc(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    char line[32];
    std::snprintf(line, sizeof line, "#crc32=%08x\n", mwd::crc32(doc));
    doc += line;
  }
  const auto r = mwd::daemon::parse_fit_state(doc);
  if (!r.state && r.error.empty()) __builtin_trap();
  if (r.state && !std::isfinite(r.state->fit.polynomial.evaluate_deg(12.5))) __builtin_trap();
  return 0;
}
