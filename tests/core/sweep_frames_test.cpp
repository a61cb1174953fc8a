// The frames kept behind a sweep for the vector model: how many per sector,
// spread over the time the sector filled, and the sector means recomputed
// from them with a bias of known truth. (Moved here from vector_mode_test.)
#include "core/sweep_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/angles.hpp"
#include "core/sweep_collector.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace mwd {
namespace {

using test::SyntheticStation;
using test::SyntheticTool;

const Eigen::Vector3d kBias(4000.0, 6200.0, 2000.0);

SyntheticStation station(double inc, double az) {
  SyntheticStation s;
  s.inclination_deg = inc;
  s.azimuth_deg = az;
  s.field = {50000.0, 60.0};
  s.interference.bias = kBias;
  s.gravity_noise = 0.0005;
  s.field_noise = 20.0;
  return s;
}

TEST(SweepFrameStore, KeepsFramesSpreadOverTheSectorAndRecomputesTheMeans) {
  SweepFrameStore store(12, 4);
  // 10 frames into sector 0: slots fill 0..3, then compaction keeps every other.
  for (int i = 0; i < 10; ++i) store.add(0, Eigen::Vector3d(i, 0, 1), Eigen::Vector3d(0, 0, 1));
  const VectorSweep kept = store.to_vector_sweep();
  ASSERT_EQ(kept.frames.size(), 3u);  // seen 0, 4, 8 with stride 4
  EXPECT_EQ(kept.frames[0].g.x(), 0.0);
  EXPECT_EQ(kept.frames[1].g.x(), 4.0);
  EXPECT_EQ(kept.frames[2].g.x(), 8.0);
  store.add(-1, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());  // out of range: ignored
  store.add(12, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
  EXPECT_EQ(store.frames(), 3u);
  store.reset();
  EXPECT_EQ(store.frames(), 0u);
  EXPECT_THROW(SweepFrameStore(12, 0), std::invalid_argument);
  EXPECT_THROW(SweepFrameStore(0, 4), std::invalid_argument);
  EXPECT_THROW(SweepFrameStore(kMaxSectors + 1, 4), std::invalid_argument);
}

TEST(SweepFrameStore, NeverKeepsMoreThanItsSlotsAndGivesTheSweepSectorBySector) {
  SweepFrameStore store(3, 8);
  for (int i = 0; i < 1000; ++i) store.add(i % 3, Eigen::Vector3d(i % 3, 0, 1), Eigen::Vector3d(0, 0, 1));
  EXPECT_LE(store.frames(), 24u);
  EXPECT_GE(store.frames(), 12u);  // at least half the slots stay in use
  const VectorSweep sweep = store.to_vector_sweep();
  ASSERT_EQ(sweep.frames.size(), store.frames());
  for (std::size_t i = 1; i < sweep.frames.size(); ++i)
    EXPECT_LE(sweep.frames[i - 1].g.x(), sweep.frames[i].g.x()) << "sector 0 first, then 1, then 2";
}

TEST(SweepFrameStore, ZeroBiasGivesTheCollectorsSectorMeans) {
  SyntheticTool tool(30);
  SweepConfig sc;
  SweepCollector collector(sc);
  SweepFrameStore store(sc.sectors, 64);
  for (const Frame& f : tool.rotation(station(70.0, 140.0), 360, 0.37)) {
    const Survey s = compute_survey(f.g, f.h);
    const SweepEvent e = collector.add(s, f.mono_ns);
    store.add(collector.sector_of(s.toolface_deg), f.g, f.h);
    if (e == SweepEvent::complete) break;
  }
  ASSERT_EQ(collector.sweeps_completed(), 1u);
  const Sweep& collected = collector.sweep();
  const Sweep same = store.corrected_sweep(collected, Eigen::Vector3d::Zero(), SurveyLimits{});
  for (int k = 0; k < collected.sectors; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(angle_diff(same.sector[i].azimuth_raw_deg, collected.sector[i].azimuth_raw_deg), 0.0, 1e-9);
    EXPECT_NEAR(angle_diff(same.sector[i].toolface_deg, collected.sector[i].toolface_deg), 0.0, 1e-9);
  }
  // With the true bias the corrected sector azimuths sit at the truth.
  const Sweep corrected = store.corrected_sweep(collected, kBias, SurveyLimits{});
  for (int k = 0; k < collected.sectors; ++k)
    EXPECT_LT(std::abs(angle_diff(corrected.sector[static_cast<std::size_t>(k)].azimuth_raw_deg, 140.0)), 0.3);
  EXPECT_LT(std::abs(angle_diff(corrected.azimuth_raw_mean_deg, 140.0)), 0.1);
  EXPECT_EQ(corrected.samples, collected.samples) << "counts and timing stay the collector's";
}

}  // namespace
}  // namespace mwd
