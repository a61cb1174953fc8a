// The per-frame path (survey, compensation, sweep collection, and the refit
// over sector means when a sweep completes) must not touch the heap.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/frame_processor.hpp"
#include "tests/support/synthetic_tool.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Counting wrappers around malloc; GCC's -Wmismatched-new-delete cannot see
// that new and delete here are a matched pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mwd {
namespace {

TEST(PerFrameAllocation, ProcessingFramesAndRefittingDoesNotAllocate) {
  ProcessorConfig cfg;
  cfg.reference_azimuth_deg = 30.0;
  FrameProcessor p(cfg);
  test::SyntheticTool tool(2);
  test::SyntheticStation st;
  st.interference.bias = {4000.0, 6200.0, 2000.0};
  st.field_noise = 20.0;
  st.gravity_noise = 0.0005;
  const auto frames = tool.rotation(st, 3600);  // ten sweeps' worth at 360 per sector round
  const long before = g_allocations.load();
  int refits = 0;
  for (const Frame& f : frames) refits += p.process(f).fit_event != FitEvent::none;
  const long during = g_allocations.load() - before;
  EXPECT_GE(refits, 1);
  EXPECT_EQ(during, 0) << "allocations on the per-frame path";
  // The counter works: a vector allocates.
  std::vector<int> v(10);
  EXPECT_GT(g_allocations.load() - before, during);
}

}  // namespace
}  // namespace mwd
