// A message from the page, validated: the commands a page may send (survey,
// calibrate), each checked member by member, the token compared in constant
// time, and turned into the display-protocol line mwdd is sent. Never throws.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mwd::web {

struct PageCommand {
  enum class Outcome {
    forward,  // send `line` to mwdd; its reply goes back with `id`
    refused,  // a command, but not allowed: COMMAND_RESULT ok false with `error`
    invalid,  // not a command at all: ERROR with `error`
  };
  Outcome outcome = Outcome::invalid;
  std::optional<std::int64_t> id;
  std::string cmd;      // "survey" or "calibrate" (when known)
  std::string line;     // the mwdd command, with its '\n' (forward)
  std::string error;    // why not (refused, invalid)
  std::string summary;  // what it asks, for the log: "survey md_m=1234.5 force=false"
};

// token empty: commands are off.
PageCommand parse_page_command(std::string_view text, bool commands_enabled, std::string_view token) noexcept;

// Equal in a time that depends on the lengths alone.
bool token_equal(std::string_view given, std::string_view expected) noexcept;

}  // namespace mwd::web
