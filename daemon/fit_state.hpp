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
#include "core/vector_tracker.hpp"

namespace mwd::daemon {

// Version 2 adds the vector model's solution; version 1 files are still read.
inline constexpr int kFitStateVersion = 2;

struct FitState {
  ActiveFit fit;
  std::vector<SectorMean> sectors;
  std::optional<VectorSolution> vector;  // the vector model in force, when there is one
};

std::string serialize_fit_state(const FitState& state);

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
