// The persisted fit: the active fit and the sector means of the sweep it
// came from, in a versioned JSON document closed by a CRC-32 line, so that
// a truncated or corrupted file is always recognised.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/compensator.hpp"
#include "core/crc32.hpp"
#include "core/sweep_collector.hpp"
#include "core/tool_calibration.hpp"
#include "core/vector_tracker.hpp"

namespace mwd::daemon {

// Version 2 adds the vector model's solution, version 3 the id of the
// calibration the fit was made under; versions 1 and 2 are still read.
inline constexpr int kFitStateVersion = 3;

struct FitState {
  // The calibration in force when the fit was made (ToolCalibration::id);
  // empty in a file of version 1 or 2, written before calibrations had ids.
  std::string calibration_id;
  ActiveFit fit;
  std::vector<SectorMean> sectors;
  std::optional<VectorSolution> vector;  // the vector model in force, when there is one
};

std::string serialize_fit_state(const FitState& state);

// Why a saved fit may not be used under the calibration now in force (a fit
// and a vector solution describe the interference as that calibration's
// vectors showed it), or empty when it may. A file from before calibration
// ids is taken as made under the inline keys, the only calibration there was.
std::string calibration_mismatch(const FitState& state, const ToolCalibration& now);

struct FitStateLoad {
  std::optional<FitState> state;
  std::string error;  // why the document was rejected, when !state
};
// Never throws; any bytes give a state or a reason.
FitStateLoad parse_fit_state(std::string_view bytes) noexcept;

// The sector means as CSV that `mwdctl fit --angle limb --azimuth column`
// refits to the same coefficients: limb_deg (the sector's circular-mean
// toolface), alpha_raw_deg, alpha_deg (the reference).
std::string sectors_csv(const FitState& state);

}  // namespace mwd::daemon
