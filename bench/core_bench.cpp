// Core figures: ns per frame for survey plus compensation, and us per refit
// (order 3) over a 12-sector sweep and over 3,600 raw samples.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/angles.hpp"
#include "core/compensator.hpp"
#include "core/frame_processor.hpp"
#include "core/sensor_model.hpp"
#include "core/survey.hpp"
#include "core/sweep_fit.hpp"
#include "core/trig_polynomial.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace {

using namespace mwd;

test::SyntheticStation paper_like_station() {
  test::SyntheticStation st;
  st.inclination_deg = 90.0;
  st.azimuth_deg = 30.0;
  st.interference.bias = {4000.0, 6200.0, 2000.0};
  st.gravity_noise = 0.0005;
  st.field_noise = 20.0;
  return st;
}

std::vector<Frame> frames(int n) {
  test::SyntheticTool tool(42);
  return tool.rotation(paper_like_station(), n);
}

ActiveFit some_fit() {
  ActiveFit f;
  f.polynomial.order = 3;
  f.polynomial.coefficients = {6.9, 17.4, 10.5, 1.0, 1.44, -0.08, 0.0};
  f.station_inclination_deg = 90.0;
  f.station_azimuth_deg = 30.0;
  f.reference_given = true;
  return f;
}

void BM_SurveyPlusCompensation(benchmark::State& state) {
  const auto fs = frames(4096);
  Compensator comp(StationTolerance{});
  comp.install(some_fit());
  std::size_t i = 0;
  for (auto _ : state) {
    const Frame& f = fs[i++ & 4095];
    const Survey s = compute_survey(f.g, f.h);
    const Correction c = comp.correct(s);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SurveyPlusCompensation);

// Everything the processing thread does per frame, including sweep binning
// and the refit whenever a sweep completes (here every 360 frames).
void BM_FrameProcessorFullPath(benchmark::State& state) {
  const auto fs = frames(3600);
  ProcessorConfig cfg;
  cfg.reference_azimuth_deg = 30.0;
  FrameProcessor p(cfg);
  std::size_t i = 0;
  for (auto _ : state) {
    Frame f = fs[i % fs.size()];
    f.mono_ns = static_cast<std::int64_t>(i) * 1'000'000;
    ++i;
    benchmark::DoNotOptimize(p.process(f));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrameProcessorFullPath);

void BM_RefitSectorMeans(benchmark::State& state) {
  SweepCollector c(SweepConfig{});
  test::SyntheticTool tool(7);
  for (const Frame& f : tool.rotation(paper_like_station(), 360)) c.add(compute_survey(f.g, f.h), f.mono_ns);
  if (c.sweeps_completed() != 1) state.SkipWithError("sweep did not complete");
  SweepReference ref;
  ref.azimuth_deg = 30.0;
  ref.given = true;
  for (auto _ : state) benchmark::DoNotOptimize(fit_sweep(c.sweep(), ref, 3, {}));
}
BENCHMARK(BM_RefitSectorMeans)->Unit(benchmark::kMicrosecond);

void BM_RefitRawSamples(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  std::vector<double> phi, delta;
  for (const Frame& f : frames(n)) {
    const Survey s = compute_survey(f.g, f.h);
    phi.push_back(s.toolface_deg);
    delta.push_back(angle_diff(30.0, s.azimuth_deg));
  }
  for (auto _ : state) benchmark::DoNotOptimize(fit_trig_polynomial(phi, delta, 3));
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_RefitRawSamples)->Arg(3600)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
