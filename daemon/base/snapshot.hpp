// The latest processed frame as one consistent value, for the outputs that
// read "the current survey" rather than every line (the PLC register map,
// WITS0). The processing thread publishes one per frame; readers on the I/O
// loop take a copy through a seqlock, so every value they see comes from the
// same frame: a PLC never reads half of one frame and half of the next.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace mwd::daemon {

struct Snapshot {
  std::uint64_t seq = 0;     // frame sequence number
  std::uint64_t frames = 0;  // frames processed so far (0: no frame yet)
  std::int64_t mono_ns = 0;  // the frame's sample time, CLOCK_MONOTONIC
  std::int64_t utc_ns = 0;   // the frame's sample time, UTC
  bool valid = false;        // survey computed (not a rejected frame)
  bool azimuth_defined = false;
  double inclination_deg = 0.0;
  double azimuth_raw_deg = 0.0;  // magnetic
  double azimuth_raw_true_deg = 0.0;
  double azimuth_raw_grid_deg = 0.0;
  double azimuth_deg = 0.0;  // compensated, magnetic
  double azimuth_true_deg = 0.0;
  double azimuth_grid_deg = 0.0;
  double toolface_deg = 0.0;
  bool toolface_magnetic = false;  // toolface_deg is the magnetic toolface
  double gravity_toolface_deg = 0.0;
  double magnetic_toolface_deg = 0.0;
  double total_gravity = 0.0;
  double total_field = 0.0;
  double dip_deg = 0.0;
  bool has_fit = false;
  bool fit_stale = false;
  std::uint64_t fit_id = 0;
  double fit_residual_rms_deg = 0.0;
  int sectors_filled = 0;
  int sectors = 0;
  // The vector model (azimuths of h - b) and the survey QC of this frame.
  bool has_vector = false;
  double azimuth_vector_deg = 0.0;  // magnetic
  double azimuth_vector_true_deg = 0.0;
  double azimuth_vector_grid_deg = 0.0;
  bool qc_gravity_fail = false;
  bool qc_field_fail = false;
  bool qc_dip_fail = false;
  // The calibration's word on this frame (core/calibration_qc.hpp).
  bool temperature_known = false;  // the link gave the tool's temperature
  double temperature_c = 0.0;      // the temperature calibrated at (the reference when unknown)
  bool calibration_out_of_range = false;
  bool calibration_expired = false;
  std::uint64_t station_surveys = 0;  // station surveys taken since start
  double still_s = 0.0;               // how long the tool has been still (0: moving, or surveys off)
};
static_assert(std::is_trivially_copyable_v<Snapshot>);

// Single writer, any number of readers: a seqlock. The writer never waits
// (the processing thread must not be held up by a reader the scheduler has
// preempted); a reader retries while a write is in progress (a write is a
// few hundred bytes, well under a microsecond) and takes no lock.
//
// Memory ordering. Every access is atomic (the snapshot is copied word by
// word), so there is no data race, and ThreadSanitizer sees the ordering
// below (it does not model stand-alone fences, so none is used):
//   writer: version = v + 1 (relaxed); each word stored with release;
//           version = v + 2 (release).
//   reader: before = version (acquire); each word loaded with acquire;
//           after = version (relaxed); the copy stands if before == after
//           and before is even.
// A copy that stands is whole. Its first load read v + 2 of some write W
// (acquire after W's last release store), so it sees every word of W or of
// a later write. If a word came from a later write W' (v' + 1 ...), that
// word's acquire load read one of W''s release stores, which come after W''s
// "v' + 1" store in the writer's order: the reader's later version load
// then reads v' + 1 or more, not `before`, and the copy is retried. On
// x86-64 release stores and acquire loads are plain moves: the per-word
// ordering costs nothing there.
class SnapshotCell {
 public:
  void publish(const Snapshot& s) noexcept {
    const std::uint32_t v = version_.load(std::memory_order_relaxed);  // the only writer
    version_.store(v + 1, std::memory_order_relaxed);                  // odd: writing
    std::uint64_t words[kWords] = {};
    std::memcpy(words, &s, sizeof s);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_release);
    version_.store(v + 2, std::memory_order_release);  // even: stable
  }

  Snapshot read() const noexcept {
    std::uint64_t words[kWords];
    while (true) {
      const std::uint32_t before = version_.load(std::memory_order_acquire);
      if (before & 1u) continue;  // a write in progress
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == before) break;
    }
    Snapshot out;
    std::memcpy(&out, words, sizeof out);
    return out;
  }

 private:
  static constexpr std::size_t kWords = (sizeof(Snapshot) + 7) / 8;
  std::atomic<std::uint32_t> version_{0};
  std::atomic<std::uint64_t> words_[kWords] = {};
};

}  // namespace mwd::daemon
