// The checksum member that closes every line of the survey log (records and
// the header): the line is a JSON object whose last member is
//
//   "crc32":"1a2b3c4d"}
//
// the CRC-32 (core/crc32.hpp, zlib's) of every byte of the line from its '{'
// up to and including the ',' before "crc32", as 8 lower-case hex digits.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "text/json_writer.hpp"

namespace mwd::survey_log {

// Closes the object w is writing (begun with the line's '{') with the
// checksum member and its '}'; the caller then finishes the line.
void end_with_crc_member(text::JsonWriter& w);

// Appends "crc32":"xxxxxxxx"}\n to out, the CRC covering out[start..]: for a
// line written by hand from its '{' up to and including a ','.
void append_crc_member(std::string& out, std::size_t start);

// Checks the checksum member of a line (without its '\n'). Empty when it
// matches; otherwise why not ("too short for a <what>", "checksum mismatch
// (stored ..., computed ...)", ...). Never throws but std::bad_alloc.
std::string check_crc_member(std::string_view line, std::string_view what);

}  // namespace mwd::survey_log
