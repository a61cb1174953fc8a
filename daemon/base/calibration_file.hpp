// The calibration file: a tool's sensor calibration (core/tool_calibration.hpp)
// as TOML, written by `mwdctl calibrate-tool` and read by mwdd and mwdctl.
// docs/calibration.md gives the format. Every key is required (a truncated
// file is refused, never half read), unknown keys are refused, and what is
// wrong is named by file, line, key and reason, as the configuration's errors are.
#pragma once

#include <string>
#include <string_view>

#include "core/tool_calibration.hpp"

namespace mwd::daemon {

inline constexpr std::string_view kCalibrationFormat = "mwd-tool-calibration";
inline constexpr int kCalibrationFormatVersion = 1;
// A serial is part of the id (SERIAL-YYYYMMDD-CRC32), which must stay within
// kMaxCalibrationIdLength: at most 40 printable characters, no blanks or quotes.
inline constexpr std::size_t kMaxCalibrationSerialLength = 40;

// Throw ConfigError ("FILE:LINE: TABLE.KEY: REASON", or the file's own error).
ToolCalibration read_calibration_file(const std::string& path);
ToolCalibration parse_calibration(std::string_view text, const std::string& name);

// Whether s is a date as valid_until is written: YYYY-MM-DD, a day that exists.
bool is_calibration_date(std::string_view s);
// Why a serial number cannot go in a calibration file, or empty when it can.
std::string calibration_serial_problem(std::string_view serial);

// The file's text for `cal` (its id as given; see calibration_id()). Numbers
// are written so that they read back to the same doubles.
std::string calibration_file_text(const ToolCalibration& cal);

// An id that names the content: SERIAL-YYYYMMDD-XXXXXXXX, the date of
// cal.made_utc and the CRC-32 of the file's text with the id left empty. Two
// files with the same id hold the same calibration.
std::string calibration_id(const ToolCalibration& cal);

}  // namespace mwd::daemon
