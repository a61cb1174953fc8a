// Test-side generator of frames with known truth: a tool at one station
// rotated through toolface, with optional bias and seeded Gaussian noise.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "core/frame.hpp"
#include "core/sensor_model.hpp"

namespace mwd::test {

struct SyntheticStation {
  double inclination_deg = 90.0;
  double azimuth_deg = 30.0;
  EarthField field{};
  MagneticInterference interference{};
  double gravity_noise = 0.0;  // per-axis sigma, g
  double field_noise = 0.0;    // per-axis sigma, nT
};

class SyntheticTool {
 public:
  explicit SyntheticTool(std::uint32_t seed = 1) : rng_(seed) {}

  Frame frame(const SyntheticStation& st, double toolface_deg, std::int64_t mono_ns);
  // n frames evenly spread over one rotation (starting at start_deg), dt_ns apart.
  std::vector<Frame> rotation(const SyntheticStation& st, int n, double start_deg = 0.0,
                              std::int64_t dt_ns = 10'000'000);

  std::int64_t now_ns() const noexcept { return t_ns_; }

 private:
  std::mt19937 rng_;
  std::uint64_t seq_ = 0;
  std::int64_t t_ns_ = 0;
};

}  // namespace mwd::test
