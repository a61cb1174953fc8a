#include "daemon/wits/wits_record.hpp"

#include <cstdio>

namespace mwd::daemon {

namespace {
void item(std::string& out, int id, double value, int decimals) {
  char line[48];
  const int n = std::snprintf(line, sizeof line, "07%02d%.*f\r\n", id, decimals, value);
  if (n > 0) out.append(line, static_cast<std::size_t>(n));
}
}  // namespace

std::optional<std::string> wits_survey_record(const Snapshot& s, const WitsRecordOptions& o,
                                              std::optional<double> depth_m) {
  if (s.frames == 0 || !s.valid) return std::nullopt;
  std::string out = "&&\r\n";
  if (depth_m) item(out, 8, *depth_m, o.decimals);
  item(out, 13, s.inclination_deg, o.decimals);
  if (s.azimuth_defined) {
    item(out, 14, s.azimuth_raw_deg, o.decimals);
    item(out, 15, o.north == WitsNorth::grid_north ? s.azimuth_grid_deg : s.azimuth_true_deg, o.decimals);
  }
  item(out, 16, s.magnetic_toolface_deg, o.decimals);
  item(out, 17, s.gravity_toolface_deg, o.decimals);
  out += "!!\r\n";
  return out;
}

}  // namespace mwd::daemon
