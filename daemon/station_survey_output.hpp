// How a station survey leaves the daemon once it is in the survey log: the
// STATION line for display clients (the acknowledgement), the snapshot WITS
// record 07 is built from, and the one-line journal summary.
#pragma once

#include <string>
#include <string_view>

#include "core/station_survey.hpp"
#include "daemon/base/snapshot.hpp"

namespace mwd::daemon {

// {"class":"STATION","logged":true,"survey":{...the survey log record...}}
// With logged false, "error" says why the survey is not in the log.
std::string format_station_line(const StationSurvey& s, bool logged, std::string_view error);

// The survey as the latest-frame snapshot the WITS record builder reads
// (both toolfaces recomputed from the averaged frame).
Snapshot station_survey_snapshot(const StationSurvey& s);

// "survey 12 (still, MD 1234.5 m): inc 45.12 azi 123.45 true (vector+polynomial), QC ok"
std::string station_survey_summary(const StationSurvey& s);

}  // namespace mwd::daemon
