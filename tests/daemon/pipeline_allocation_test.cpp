// The pipeline's per-frame path, run by its own threads, must not touch the
// heap: not for a frame whose survey is rejected (the warning is formatted
// into a fixed buffer, and only when the rate limiter lets it out), nor for
// the SURVEY line made for a client that takes every frame.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "daemon/pipeline.hpp"
#include "tests/daemon/scripted_link.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Counting wrappers around malloc; GCC's -Wmismatched-new-delete cannot see
// that new and delete here are a matched pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mwd::daemon {
namespace {

// Waits (without allocating) until the pipeline has processed `frames`.
bool wait_processed(const Pipeline& p, std::uint64_t frames) {
  for (int i = 0; i < 20'000; ++i) {  // 20 s
    if (p.snapshot().frames >= frames) return true;
    const timespec ts{0, 1'000'000};
    ::nanosleep(&ts, nullptr);
  }
  return false;
}

bool wait_link_up(const Pipeline& p) {
  for (int i = 0; i < 20'000; ++i) {  // 20 s
    if (p.link_up()) return true;
    const timespec ts{0, 1'000'000};
    ::nanosleep(&ts, nullptr);
  }
  return false;
}

TEST(PipelineAllocation, RejectedFramesAllocateNothingWhetherTheirWarningIsLoggedOrDropped) {
  auto link = std::make_unique<test::ScriptedLink>(false);  // every survey rejected: zero gravity
  test::ScriptedLink& frames = *link;
  PipelineConfig config;
  config.ring_frames = 8192;
  config.output_lines = 8192;  // nobody reads the output ring here: it must not overflow either
  Pipeline pipeline(config, std::move(link));
  pipeline.set_output_plan(Pipeline::output_plan_for(1, std::numeric_limits<double>::infinity()));
  pipeline.start();

  // The first rejection registers its cause with the rate limiter, once; so
  // does the link's first state change ("up"), which the acquisition thread
  // logs a few polls after the first frame: wait for both before counting.
  frames.release(1);
  ASSERT_TRUE(wait_processed(pipeline, 1));
  ASSERT_TRUE(wait_link_up(pipeline));
  const long before = g_allocations.load();
  // The next four warnings are logged, the fifth notes the burst's end, the
  // rest are counted: every branch of the limiter, one frame at a time and
  // in bursts.
  constexpr std::uint64_t kFrames = 3000;
  for (std::uint64_t i = 0; i < 20; ++i) {
    frames.release(1);
    ASSERT_TRUE(wait_processed(pipeline, 2 + i));
  }
  frames.release(kFrames - 20);
  ASSERT_TRUE(wait_processed(pipeline, 1 + kFrames));
  const long during = g_allocations.load() - before;

  pipeline.stop();
  StatusReport status;
  pipeline.fill_status(status);
  EXPECT_EQ(status.frames_processed, 1 + kFrames);
  EXPECT_EQ(status.bad_frames, 1 + kFrames) << "every frame was a rejected one";
  EXPECT_EQ(status.output_drops, 0u);
  EXPECT_GE(pipeline.output().size(), 1 + kFrames) << "each rejected frame still made its SURVEY line";
  EXPECT_EQ(during, 0) << "allocations on the rejected-frame path";
  // The counter works: a vector allocates.
  std::vector<int> v(10);
  EXPECT_GT(g_allocations.load() - before, during);
}

}  // namespace
}  // namespace mwd::daemon
