#include "core/sweep_frames.hpp"

#include <stdexcept>
#include <string>

#include "core/angles.hpp"

namespace mwd {

SweepFrameStore::SweepFrameStore(int sectors, int frames_per_sector)
    : sectors_(sectors), per_sector_(frames_per_sector) {
  if (sectors < 1 || sectors > kMaxSectors)
    throw std::invalid_argument("SweepFrameStore: sectors must be in [1, " + std::to_string(kMaxSectors) + "]");
  if (frames_per_sector < 1 || frames_per_sector > 4096)
    throw std::invalid_argument("SweepFrameStore: frames_per_sector must be in [1, 4096]");
  slots_.resize(static_cast<std::size_t>(sectors) * static_cast<std::size_t>(frames_per_sector));
  state_.resize(static_cast<std::size_t>(sectors));
}

void SweepFrameStore::reset() noexcept {
  for (SectorState& s : state_) s = SectorState{};
}

void SweepFrameStore::add(int sector, const Eigen::Vector3d& g, const Eigen::Vector3d& h) noexcept {
  if (sector < 0 || sector >= sectors_) return;
  SectorState& st = state_[static_cast<std::size_t>(sector)];
  const std::uint32_t n = st.seen++;
  if (n % st.stride != 0) return;
  if (st.kept == static_cast<std::uint32_t>(per_sector_)) {
    // Full: keep every other frame and sample half as often from now on,
    // so the kept frames still span the whole time spent in the sector.
    for (std::uint32_t i = 0; 2 * i < st.kept; ++i) slot(sector, i) = slot(sector, 2 * i);
    st.kept = (st.kept + 1) / 2;
    st.stride *= 2;
    if (n % st.stride != 0) return;
  }
  slot(sector, st.kept++) = Slot{g, h};
}

std::size_t SweepFrameStore::frames() const noexcept {
  std::size_t n = 0;
  for (const SectorState& s : state_) n += s.kept;
  return n;
}

VectorSweep SweepFrameStore::to_vector_sweep() const {
  VectorSweep out;
  out.frames.reserve(frames());
  for (int k = 0; k < sectors_; ++k)
    for (std::uint32_t i = 0; i < state_[static_cast<std::size_t>(k)].kept; ++i)
      out.frames.push_back(VectorFrame{slot(k, i).g, slot(k, i).h});
  return out;
}

Sweep SweepFrameStore::corrected_sweep(const Sweep& collected, const Eigen::Vector3d& bias,
                                       const SurveyLimits& limits) const noexcept {
  Sweep out = collected;
  CircularMean sweep_az;
  for (int k = 0; k < collected.sectors && k < sectors_; ++k) {
    const SectorState& st = state_[static_cast<std::size_t>(k)];
    CircularMean tf, az;
    double inc = 0.0;
    for (std::uint32_t i = 0; i < st.kept; ++i) {
      const Slot& s = slot(k, i);
      const Survey v = compute_survey(s.g, s.h - bias, limits);
      if (!v.ok()) continue;
      tf.add(v.toolface_deg);
      az.add(v.azimuth_deg);
      inc += v.inclination_deg;
    }
    SectorMean& m = out.sector[static_cast<std::size_t>(k)];
    if (az.count() > 0) {
      m.toolface_deg = tf.mean_deg();
      m.azimuth_raw_deg = az.mean_deg();
      m.inclination_deg = inc / static_cast<double>(az.count());
    }
    sweep_az.add(m.azimuth_raw_deg);
  }
  out.azimuth_raw_mean_deg = sweep_az.mean_deg();
  return out;
}

}  // namespace mwd
