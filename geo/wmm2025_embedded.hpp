// The WMM2025 coefficient file (data/wmm/WMM2025.COF, NOAA/NCEI, public
// domain), embedded at build time: pass it to mwd::parse_wmm_coefficients.
#pragma once

#include <string_view>

namespace mwd::geo {

std::string_view wmm2025_cof_text() noexcept;

}  // namespace mwd::geo
