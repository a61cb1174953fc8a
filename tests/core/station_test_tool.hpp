// Test-side tool for the station tests: frames of a tool at a known attitude,
// from the sensor model, with seeded per-axis Gaussian noise of the size a
// real MWD tool shows, at a fixed frame rate.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "core/frame.hpp"
#include "core/sensor_model.hpp"
#include "core/station_detector.hpp"
#include "core/survey.hpp"

namespace mwd::test {

class StationTestTool {
 public:
  static constexpr double kGravityNoiseG = 0.0005;
  static constexpr double kFieldNoiseNt = 20.0;
  static constexpr std::int64_t kStartMonoNs = 5'000'000'000;
  static constexpr std::int64_t kUtcOffsetNs = 1'750'000'000'000'000'000;

  StationTestTool(double rate_hz, std::uint32_t seed, double gravity_noise_g = kGravityNoiseG,
                  double field_noise_nt = kFieldNoiseNt)
      : dt_ns_(static_cast<std::int64_t>(std::llround(1e9 / rate_hz))),
        gravity_noise_g_(gravity_noise_g),
        field_noise_nt_(field_noise_nt),
        rng_(seed) {
    interference_.bias = {1200.0, -800.0, 400.0};
  }

  // Noiseless readings at an attitude, in g and nT.
  SensorReadings truth(const Attitude& a, double gravity = 1.0) const {
    return ideal_readings(a, field_, interference_, gravity);
  }

  // The next frame: the attitude's readings plus noise (and any extra g,
  // e.g. the pipe's axial acceleration), then time moves on one frame.
  Frame next(const Attitude& a, double gravity = 1.0, const Eigen::Vector3d& extra_g = Eigen::Vector3d::Zero()) {
    const SensorReadings r = truth(a, gravity);
    Frame f;
    f.mono_ns = mono_ns_;
    f.utc_ns = mono_ns_ + kUtcOffsetNs;
    f.seq = seq_++;
    for (int i = 0; i < 3; ++i) {
      f.g[i] = r.g[i] + extra_g[i] + gravity_noise_g_ * unit_(rng_);
      f.h[i] = r.h[i] + field_noise_nt_ * unit_(rng_);
    }
    mono_ns_ += dt_ns_;
    return f;
  }

  double t_s() const noexcept { return static_cast<double>(mono_ns_ - kStartMonoNs) * 1e-9; }
  std::int64_t mono_ns() const noexcept { return mono_ns_; }
  void skip(double seconds) noexcept { mono_ns_ += static_cast<std::int64_t>(std::llround(seconds * 1e9)); }
  void set_mono_ns(std::int64_t t) noexcept { mono_ns_ = t; }
  std::int64_t dt_ns() const noexcept { return dt_ns_; }

 private:
  EarthField field_{50000.0, 60.0};
  MagneticInterference interference_;
  std::int64_t mono_ns_ = kStartMonoNs;
  std::int64_t dt_ns_;
  std::uint64_t seq_ = 0;
  double gravity_noise_g_;
  double field_noise_nt_;
  std::mt19937 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

inline StationEvent feed(StationDetector& d, const Frame& f) { return d.update(f, compute_survey(f.g, f.h)); }

}  // namespace mwd::test
