// libFuzzer: any bytes as a calibration file give a calibration that passes
// its own check, or a ConfigError with a message; never a crash or another
// exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "daemon/base/calibration_file.hpp"
#include "daemon/base/config_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const mwd::ToolCalibration cal = mwd::daemon::parse_calibration(text, "fuzz.cal");
    if (cal.check()) __builtin_trap();  // a calibration that was let through must be sound
    if (cal.id.empty() || cal.serial.empty()) __builtin_trap();
  } catch (const mwd::daemon::ConfigError& e) {
    if (std::string_view(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
