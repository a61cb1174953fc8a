#include "tools/mwd-sim/rtu/truth_log.hpp"

#include <cerrno>
#include <system_error>

namespace mwd::sim {

TruthLog::TruthLog(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (file_ == nullptr) throw std::system_error(errno, std::generic_category(), "--truth-log " + path);
  std::fputs("t_s,counter,status,gx,gy,gz,hx,hy,hz,station,inclination_deg,azimuth_deg,toolface_deg,reply\n", file_);
}

TruthLog::~TruthLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void TruthLog::write(double t_s, std::uint16_t counter, std::uint16_t status, const SimSample& s,
                     const char* reply) noexcept {
  std::fprintf(file_, "%.6f,%u,%u,%d,%d,%d,%d,%d,%d,%zu,%.6f,%.6f,%.6f,%s\n", t_s, counter, status, s.g[0], s.g[1],
               s.g[2], s.h[0], s.h[1], s.h[2], s.station, s.truth.inclination_deg, s.truth.azimuth_deg,
               s.truth.toolface_deg, reply);
}

void TruthLog::flush() noexcept { std::fflush(file_); }

}  // namespace mwd::sim
