// `mwdctl watch` (a live view for the rig floor) and `mwdctl status`.
#pragma once

#include <iosfwd>

namespace mwd::tools {

int watch_main(int argc, char** argv, std::ostream& out, std::ostream& err);
int status_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
