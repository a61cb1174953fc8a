// `mwdctl survey [--md M] [--force]`: asks mwdd for a station survey now and
// prints it once mwdd has logged it (the STATION line), or why it refused.
#pragma once

#include <iosfwd>

namespace mwd::tools {

// Exit codes: 0 logged, 1 refused / not logged / no answer, 2 usage.
int survey_request_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
