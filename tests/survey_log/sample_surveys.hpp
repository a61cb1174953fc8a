// Deterministic station surveys for the survey log tests: every field set,
// and by id a NaN depth, no vector azimuth, an undefined azimuth, failing or
// unchecked QC, each trigger, toolface kind and model.
#pragma once

#include <cstdint>

#include "core/station_survey.hpp"

namespace mwd::survey_log::testing {

// Base time: 2026-07-02T05:46:40.123Z plus ten minutes per id.
inline constexpr std::int64_t kSampleBaseUtcNs = 1'782'971'200'123'456'789;

StationSurvey sample_survey(std::uint64_t id);

}  // namespace mwd::survey_log::testing
