// `mwdctl stand-capture`: a calibration-stand run recorded through a running
// mwdd, one averaged row of raw counts per stand position, in the CSV that
// `mwdctl calibrate-tool` reads (docs/calibration.md).
#pragma once

#include <iosfwd>

namespace mwd::tools {

// The operator's answers (Enter, typed positions) come from `in`.
int stand_capture_main(int argc, char** argv, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace mwd::tools
