// WITS Level 0 records for the rig's electronic drilling recorder: record 07
// (directional survey) built from the latest snapshot. A record is
//   &&\r\n  then one  RRIIvalue\r\n  line per item  then  !!\r\n
// where RR is the record number and II the item number (0713 = record 07,
// item 13). docs/wits0.md is the reference.
#pragma once

#include <optional>
#include <string>

#include "daemon/base/snapshot.hpp"

namespace mwd::daemon {

enum class WitsNorth { true_north, grid_north };

struct WitsRecordOptions {
  WitsNorth north = WitsNorth::true_north;  // which north item 0715 is referenced to
  int decimals = 2;
};

// Items 0713 inclination, 0714 uncorrected (raw magnetic) azimuth, 0715
// corrected azimuth (compensated, to true or grid north), 0716 magnetic
// toolface, 0717 gravity toolface; 0708 hole depth when depth_m is given.
// Items without a valid value (azimuth undefined near vertical) are left out.
// Returns nothing when the snapshot holds no valid survey.
std::optional<std::string> wits_survey_record(const Snapshot& s, const WitsRecordOptions& options,
                                              std::optional<double> depth_m = std::nullopt);

}  // namespace mwd::daemon
