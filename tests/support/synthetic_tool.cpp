#include "tests/support/synthetic_tool.hpp"

namespace mwd::test {

Frame SyntheticTool::frame(const SyntheticStation& st, double toolface_deg, std::int64_t mono_ns) {
  const SensorReadings r =
      ideal_readings({st.inclination_deg, st.azimuth_deg, toolface_deg}, st.field, st.interference);
  std::normal_distribution<double> gn(0.0, st.gravity_noise > 0 ? st.gravity_noise : 1.0);
  std::normal_distribution<double> hn(0.0, st.field_noise > 0 ? st.field_noise : 1.0);
  Frame f;
  f.mono_ns = mono_ns;
  f.utc_ns = 1'765'000'000'000'000'000 + mono_ns;
  f.seq = seq_++;
  f.g = r.g;
  f.h = r.h;
  for (int i = 0; i < 3; ++i) {
    if (st.gravity_noise > 0) f.g[i] += gn(rng_);
    if (st.field_noise > 0) f.h[i] += hn(rng_);
  }
  t_ns_ = mono_ns;
  return f;
}

std::vector<Frame> SyntheticTool::rotation(const SyntheticStation& st, int n, double start_deg, std::int64_t dt_ns) {
  std::vector<Frame> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    t_ns_ += dt_ns;
    out.push_back(frame(st, start_deg + 360.0 * i / n, t_ns_));
  }
  return out;
}

}  // namespace mwd::test
