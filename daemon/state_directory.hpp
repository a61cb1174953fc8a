// The state directory itself: created at start, and created again when it
// was removed while mwdd runs (an operator's rm -r, a tmpfs remounted), so
// that the fit and the survey log can be written again without a restart.
#pragma once

#include <string>

namespace mwd::daemon {

// Creates path and any missing parents (mode 0750), like mkdir -p. Returns
// false with a reason naming the part that could not be created.
bool ensure_directory(const std::string& path, std::string& error);

}  // namespace mwd::daemon
