// Collects a full rotation sweep at one station: toolface is binned into
// equal sectors centred on multiples of the sector width (sector 0 covers
// -w/2..w/2), each sector keeping circular means of toolface and raw azimuth,
// the mean inclination and a count. The sweep is complete when every sector
// holds enough samples and the tool stayed at one station throughout.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "core/angles.hpp"
#include "core/config_problem.hpp"
#include "core/survey.hpp"

namespace mwd {

inline constexpr int kMaxSectors = 72;

struct SweepConfig {
  int sectors = 12;                          // sector width = 360 / sectors
  int order = 3;                             // polynomial order the sweep must support
  std::uint32_t min_samples_per_sector = 3;  // samples every sector needs
  double inclination_tolerance_deg = 1.0;    // max spread of inclination within one sweep
  double gravity_tolerance = 0.02;           // max spread of |g|, as a fraction of |g|
  double max_duration_s = 300.0;             // a sweep taking longer starts again

  // The first setting out of its bound, or nothing (core/config_problem.hpp).
  std::optional<ConfigProblem> check() const noexcept;
  void validate() const;  // throws std::invalid_argument naming the setting and the reason
  double sector_width_deg() const noexcept { return 360.0 / sectors; }
};

struct SectorMean {
  double toolface_deg = 0.0;     // circular mean
  double azimuth_raw_deg = 0.0;  // circular mean
  double inclination_deg = 0.0;  // arithmetic mean
  std::uint32_t count = 0;
};

// A completed sweep, self-contained (fixed storage, no allocation).
struct Sweep {
  std::array<SectorMean, kMaxSectors> sector{};
  int sectors = 0;
  std::uint64_t samples = 0;
  double inclination_deg = 0.0;       // mean of the sector means
  double total_gravity = 0.0;         // mean over all samples
  double azimuth_raw_mean_deg = 0.0;  // circular mean of the sector means (equal weights)
  ToolfaceKind toolface_kind = ToolfaceKind::gravity;
  std::int64_t start_mono_ns = 0;
  std::int64_t end_mono_ns = 0;

  std::span<const SectorMean> sectors_view() const noexcept {
    return {sector.data(), static_cast<std::size_t>(sectors)};
  }
};

enum class SweepEvent : std::uint8_t {
  added,                      // sample binned, sweep still open
  complete,                   // this sample completed the sweep: read sweep() now
  ignored_bad_survey,         // survey status was not ok
  ignored_azimuth_undefined,  // near vertical: no azimuth to learn from
  restarted_inclination,      // inclination left the tolerance band: new sweep from this sample
  restarted_gravity,          // |g| not stable (tool moving): new sweep from this sample
  restarted_timeout,          // sweep took longer than max_duration_s
  restarted_toolface_kind,    // toolface switched between gravity and magnetic
};
const char* to_string(SweepEvent e) noexcept;
constexpr bool is_restart(SweepEvent e) noexcept {
  return e == SweepEvent::restarted_inclination || e == SweepEvent::restarted_gravity ||
         e == SweepEvent::restarted_timeout || e == SweepEvent::restarted_toolface_kind;
}

class SweepCollector {
 public:
  explicit SweepCollector(const SweepConfig& config);  // validates; throws std::invalid_argument

  SweepEvent add(const Survey& survey, std::int64_t mono_ns) noexcept;
  void restart() noexcept;

  // Index of the sector a toolface falls in.
  int sector_of(double toolface_deg) const noexcept;

  // Progress of the open sweep.
  int sectors_filled() const noexcept { return filled_; }
  int sectors() const noexcept { return config_.sectors; }
  std::uint64_t filled_mask() const noexcept { return filled_mask_; }
  std::uint64_t samples() const noexcept { return samples_; }
  std::uint64_t sweeps_completed() const noexcept { return completed_; }
  std::uint64_t restarts() const noexcept { return restarts_; }
  const SweepConfig& config() const noexcept { return config_; }

  // The last completed sweep (valid after add() returned complete).
  const Sweep& sweep() const noexcept { return last_; }

 private:
  struct Accumulator {
    CircularMean toolface;
    CircularMean azimuth;
    double inclination_sum = 0.0;
  };
  void begin(const Survey& s, std::int64_t mono_ns) noexcept;
  void bin(const Survey& s) noexcept;
  void finish(std::int64_t mono_ns) noexcept;

  SweepConfig config_;
  std::array<Accumulator, kMaxSectors> acc_{};
  bool open_ = false;
  int filled_ = 0;
  std::uint64_t filled_mask_ = 0;  // bit per sector for the first 64 sectors
  std::uint64_t samples_ = 0;
  std::int64_t start_ns_ = 0;
  double inc_min_ = 0.0, inc_max_ = 0.0;
  double g_min_ = 0.0, g_max_ = 0.0, g_sum_ = 0.0;
  ToolfaceKind kind_ = ToolfaceKind::gravity;
  std::uint64_t completed_ = 0;
  std::uint64_t restarts_ = 0;
  Sweep last_{};
};

}  // namespace mwd
