#include "tools/mwd-sim/stand_pose.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace mwd::sim {

std::optional<StandPosition> parse_stand_position(const std::string& text) {
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    StandPosition p;
    std::string rest;
    if (!(fields >> p.attitude.inclination_deg >> p.attitude.azimuth_deg >> p.attitude.toolface_deg >>
          p.temperature_c) ||
        (fields >> rest))
      return std::nullopt;
    const auto finite = [](double v) { return std::isfinite(v); };
    if (!finite(p.attitude.azimuth_deg) || !finite(p.attitude.toolface_deg) ||
        !(p.attitude.inclination_deg >= 0.0 && p.attitude.inclination_deg <= 180.0) ||
        !(p.temperature_c >= -60.0 && p.temperature_c <= 250.0))
      return std::nullopt;
    return p;
  }
  return std::nullopt;
}

void StandPose::update(ToolModel& model) {
  const auto now = std::chrono::steady_clock::now();
  if (!held_) {
    model.hold(Attitude{}, 25.0);
    held_ = true;
  }
  if (now < next_look_) return;
  next_look_ = now + std::chrono::milliseconds(20);
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return;  // not written yet: stay where the stand is
  if (st.st_mtim.tv_sec == mtime_.tv_sec && st.st_mtim.tv_nsec == mtime_.tv_nsec && st.st_size == size_) return;
  mtime_ = st.st_mtim;
  size_ = st.st_size;
  std::ifstream f(path_);
  std::stringstream text;
  text << f.rdbuf();
  const auto p = parse_stand_position(text.str());
  if (!p) {
    if (reported_ != text.str())
      std::fprintf(stderr, "mwd-sim: %s: not a stand position \"INC AZI TF TEMP\": kept the last one\n", path_.c_str());
    reported_ = text.str();
    return;
  }
  model.hold(p->attitude, p->temperature_c);
}

}  // namespace mwd::sim
