// The one way an errno value becomes text in a message: strerror_r, which
// (unlike strerror) shares no buffer between threads. The words are libc's
// ("No such file or directory"), the same as strerror's.
#pragma once

#include <string>
#include <string_view>

namespace mwd::text {

std::string errno_text(int error_number);

// "WHAT PATH: REASON", the shape of a failed file operation's message
// ("cannot create /var/lib/mwdd/fit.json.tmp: Permission denied").
std::string errno_text(std::string_view what, std::string_view path, int error_number);

}  // namespace mwd::text
