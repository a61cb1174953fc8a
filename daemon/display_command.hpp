// Commands a display client may send: one JSON object per line.
//   {"cmd":"status"}
//   {"cmd":"watch","rate_hz":N}        N > 0 throttles SURVEY to N per second; 0 = every frame
//   {"cmd":"calibrate","reference_azimuth_deg":30.0}
// Unknown keys are ignored (forward compatibility); anything else is an error.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace mwd::daemon {

struct DisplayCommand {
  enum class Kind : std::uint8_t { status, watch, calibrate };
  Kind kind = Kind::status;
  double rate_hz = 0.0;
  double reference_azimuth_deg = 0.0;
};

struct ParsedCommand {
  bool ok = false;
  DisplayCommand command;
  std::string error;  // why it was refused, when !ok
};

// Never throws; any input gives either a command or a reason.
ParsedCommand parse_display_command(std::string_view line) noexcept;

}  // namespace mwd::daemon
