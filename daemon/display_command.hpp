// Commands a display client may send: one JSON object per line.
//   {"cmd":"status"}
//   {"cmd":"watch","rate_hz":N}        N > 0 throttles SURVEY to N per second; 0 = every frame
//   {"cmd":"calibrate","reference_azimuth_deg":30.0}
//   {"cmd":"survey","md_m":1234.5}     a station survey now; md_m (measured depth) is optional;
//                                      refused while the tool moves unless "force":true
//   {"cmd":"state"}                    (1.2) the latest FIT, VECTOR and STATUS in one STATE line
//   {"cmd":"surveys","since":N,"limit":M}  (1.2) the survey log's records with an id above N
//   {"cmd":"average","seconds":S,"id":N}  (1.3) the raw counts averaged over the next S seconds of
//                                      frames, sent as an AVERAGE line carrying the request's id N
//                                      (optional, a whole number; 0 when not given)
// Unknown keys are ignored (forward compatibility); anything else is an error.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace mwd::daemon {

struct DisplayCommand {
  enum class Kind : std::uint8_t { status, watch, calibrate, survey, state, surveys, average };
  static constexpr double kMaxAverageSeconds = 600.0;
  static constexpr std::uint64_t kDefaultSurveyLimit = 100;
  static constexpr std::uint64_t kMaxSurveyLimit = 500;  // a reply stays well inside a client's buffer
  Kind kind = Kind::status;
  double rate_hz = 0.0;
  double reference_azimuth_deg = 0.0;
  double md_m = std::numeric_limits<double>::quiet_NaN();  // survey: NaN when no depth was given
  bool force = false;                                      // survey: take it even though the tool is moving
  std::uint64_t since = 0;                                 // surveys: records with an id above this
  std::uint64_t limit = kDefaultSurveyLimit;               // surveys: at most this many in one reply
  double seconds = 0.0;                                    // average: how long
  std::uint64_t request_id = 0;                            // average: echoed in AVERAGING and AVERAGE
};

struct ParsedCommand {
  bool ok = false;
  DisplayCommand command;
  std::string error;  // why it was refused, when !ok
};

// Never throws; any input gives either a command or a reason.
ParsedCommand parse_display_command(std::string_view line) noexcept;

}  // namespace mwd::daemon
