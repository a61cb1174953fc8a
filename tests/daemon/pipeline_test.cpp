// The pipeline's three threads together: the acquisition thread hands
// frames over (SPSC ring + condition variable), the processing thread publishes snapshots
// (seqlock) and lines (SPSC ring + eventfd), and this test plays the I/O
// loop. Run under ThreadSanitizer too (the tsan preset).
#include "daemon/pipeline.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string_view>
#include <thread>

#include "tests/daemon/scripted_link.hpp"

namespace mwd::daemon {
namespace {

using Clock = std::chrono::steady_clock;

// The "seq" member of a SURVEY line.
std::uint64_t seq_of(std::string_view line) {
  const auto at = line.find("\"seq\":");
  if (at == std::string_view::npos) return 0;
  return std::strtoull(line.data() + at + 6, nullptr, 10);
}

struct Rig {
  explicit Rig(bool valid_frames = true, std::size_t ring_frames = 4096) {
    auto l = std::make_unique<test::ScriptedLink>(valid_frames);
    link = l.get();
    PipelineConfig config;
    config.ring_frames = ring_frames;
    pipeline = std::make_unique<Pipeline>(config, std::move(l));
  }
  // As the I/O loop does: wait for the eventfd, then drain the output ring.
  // Returns the SURVEY lines seen; checks they come in order, one per frame.
  std::uint64_t drain_surveys(std::uint64_t& last_seq, int wait_ms) {
    pollfd p{pipeline->output_eventfd(), POLLIN, 0};
    if (::poll(&p, 1, wait_ms) == 1) {
      std::uint64_t v;
      EXPECT_EQ(::read(p.fd, &v, sizeof v), static_cast<ssize_t>(sizeof v));
    }
    std::uint64_t n = 0;
    while (const OutputLine* line = pipeline->output().begin_read()) {
      if (line->cls == LineClass::survey) {
        const std::uint64_t seq = seq_of({line->text, line->len});
        EXPECT_EQ(seq, last_seq + 1) << std::string_view(line->text, line->len);
        last_seq = seq;
        ++n;
      }
      pipeline->output().commit_read();
    }
    return n;
  }
  test::ScriptedLink* link = nullptr;
  std::unique_ptr<Pipeline> pipeline;
};

constexpr double kEveryFrame = std::numeric_limits<double>::infinity();

TEST(Pipeline, EveryFrameReachesTheOutputInOrderWhileSnapshotsStayConsistent) {
  Rig rig;
  rig.pipeline->set_output_plan(Pipeline::output_plan_for(1, kEveryFrame));
  rig.pipeline->start();
  // A second reader of the snapshot, as the PLC and WITS outputs are.
  std::atomic<bool> stop{false};
  std::uint64_t torn = 0, reads = 0;
  std::thread reader([&] {
    std::uint64_t last = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const Snapshot s = rig.pipeline->snapshot();
      ++reads;
      if (s.frames == 0) continue;
      torn += s.frames != s.seq || s.seq < last;  // no frame is dropped here: seq = frames processed
      last = s.seq;
    }
  });
  constexpr std::uint64_t kFrames = 20'000;
  std::uint64_t last_seq = 0, surveys = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  for (std::uint64_t released = 0; surveys < kFrames && Clock::now() < deadline;) {
    // In bursts of 1 to 64, with the calibration command between them; at
    // most 1024 frames ahead of the lines (the ring holds 4096).
    if (released < kFrames && released - surveys < 1024) {
      const std::uint64_t burst = std::min<std::uint64_t>(1 + released % 64, kFrames - released);
      rig.link->release(burst);
      released += burst;
      if (released % 1024 < 64) rig.pipeline->calibrate(30.0);
    }
    surveys += rig.drain_surveys(last_seq, 100);
  }
  stop = true;
  reader.join();
  rig.pipeline->stop();
  StatusReport status;
  rig.pipeline->fill_status(status);
  EXPECT_EQ(surveys, kFrames);
  EXPECT_EQ(status.frames_processed, kFrames);
  EXPECT_EQ(status.ring_drops, 0u);
  EXPECT_EQ(status.output_drops, 0u);
  EXPECT_EQ(torn, 0u) << "of " << reads << " snapshot reads";
  EXPECT_GT(reads, 0u);
}

// A frame wakes the sleeping processing thread at once: with the batch time
// set to an hour, a lost wake-up would leave it asleep and fail the wait.
TEST(Pipeline, EachSingleFrameWakesTheSleepingProcessingThread) {
  Rig rig;
  rig.pipeline->set_output_plan({Pipeline::OutputWakeups::per_frame, 3'600'000'000'000});
  rig.pipeline->start();
  std::uint64_t last_seq = 0;
  for (std::uint64_t i = 1; i <= 300; ++i) {
    rig.link->release(1);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    std::uint64_t surveys = 0;
    while (surveys == 0 && Clock::now() < deadline) surveys = rig.drain_surveys(last_seq, 100);
    ASSERT_EQ(surveys, 1u) << "frame " << i << " was not processed within 10 s";
    // Let both threads fall asleep again before the next frame.
    if (i % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  rig.pipeline->stop();
}

// With no client the processing thread takes frames in batches, and still
// every frame is processed.
TEST(Pipeline, WithoutClientsFramesAreBatchedButAllProcessed) {
  Rig rig;
  rig.pipeline->set_output_plan(Pipeline::output_plan_for(0, 0.0));
  rig.pipeline->start();
  rig.link->release(2000);  // fewer than the ring holds: none is dropped however late the batch
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (rig.pipeline->snapshot().frames < 2000 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(rig.pipeline->snapshot().frames, 2000u);
  EXPECT_EQ(rig.pipeline->output().size(), 0u) << "no SURVEY lines are made for nobody";
  rig.pipeline->stop();
}

// stop() ends the acquisition first and then lets the processing thread
// finish: no frame that was handed over is left behind.
TEST(Pipeline, StopProcessesEveryFrameAlreadyHandedOver) {
  Rig rig(true, 1 << 16);
  rig.pipeline->set_output_plan(Pipeline::output_plan_for(0, 0.0));  // batched: frames wait in the ring
  rig.pipeline->start();
  rig.link->release(50'000);
  while (rig.link->delivered() < 50'000) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  rig.pipeline->stop();
  StatusReport status;
  rig.pipeline->fill_status(status);
  EXPECT_EQ(status.ring_drops, 0u);
  EXPECT_EQ(status.frames_processed, 50'000u);
}

}  // namespace
}  // namespace mwd::daemon
