// The frames behind a sweep, kept for the vector interference model, which
// needs the full g and h vectors rather than the sector means of angles.
// Storage is fixed at construction: each sector keeps at most a set number of
// frames, spread over the whole time the sector was being filled (when a
// sector's slots are full, every other frame is dropped and the sampling
// stride doubles), so no allocation happens per frame.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/survey.hpp"
#include "core/sweep_collector.hpp"
#include "core/vector_model.hpp"

namespace mwd {

class SweepFrameStore {
 public:
  // Allocates sectors * frames_per_sector slots once. Throws std::invalid_argument
  // for a frames_per_sector below 1.
  SweepFrameStore(int sectors, int frames_per_sector);

  void reset() noexcept;
  // Keeps (or skips) one frame binned into sector. No allocation.
  void add(int sector, const Eigen::Vector3d& g, const Eigen::Vector3d& h) noexcept;

  std::size_t frames() const noexcept;
  int frames_per_sector() const noexcept { return per_sector_; }
  // Copies the kept frames into a sweep for the vector model (allocates: once per sweep).
  VectorSweep to_vector_sweep() const;

  // The collected sweep recomputed with the field h - bias: per sector the
  // circular means of toolface and of the vector-corrected azimuth over the
  // kept frames. Sectors, counts and timing stay those of the collected sweep.
  Sweep corrected_sweep(const Sweep& collected, const Eigen::Vector3d& bias, const SurveyLimits& limits) const noexcept;

 private:
  struct Slot {
    Eigen::Vector3d g;
    Eigen::Vector3d h;
  };
  struct SectorState {
    std::uint32_t kept = 0;
    std::uint32_t seen = 0;
    std::uint32_t stride = 1;
  };
  Slot& slot(int sector, std::uint32_t i) noexcept {
    return slots_[static_cast<std::size_t>(sector) * static_cast<std::size_t>(per_sector_) + i];
  }
  const Slot& slot(int sector, std::uint32_t i) const noexcept {
    return slots_[static_cast<std::size_t>(sector) * static_cast<std::size_t>(per_sector_) + i];
  }

  int sectors_;
  int per_sector_;
  std::vector<Slot> slots_;
  std::vector<SectorState> state_;
};

}  // namespace mwd
