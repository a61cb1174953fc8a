// A ToolLink that runs mwd-sim's tool model in-process: no bus, no serial
// line. It is the embedded default source for demos without hardware and the
// source of the pipeline benchmark. Frames are produced at rate_hz against
// the monotonic clock, in batches as large as the caller's buffer.
#pragma once

#include <memory>
#include <string>

#include "drivers/tool_link.hpp"
#include "sim/tool_model.hpp"

namespace mwd::drivers {

struct SimulatedLinkConfig {
  sim::ToolModelConfig model = sim::scenario("demo");
  double rate_hz = 100.0;
  bool temperature = false;  // the frames carry the model's temperature (the links' optional channel)
  void validate() const;     // throws std::invalid_argument
};

class SimulatedLink final : public ToolLink {
 public:
  explicit SimulatedLink(SimulatedLinkConfig config);

  bool open(std::string& error) override;
  std::size_t poll(std::span<RawFrame> out, int max_wait_ms) noexcept override;
  void close() noexcept override;
  LinkState state() const noexcept override { return state_; }
  LinkCounters counters() const noexcept override { return counters_; }
  std::string describe() const override;
  std::string last_error() const override { return {}; }

  // The truth of the sample with the given sequence number (for tests).
  Attitude truth_of(std::uint64_t seq) const noexcept;

 private:
  SimulatedLinkConfig config_;
  sim::ToolModel model_;
  LinkState state_ = LinkState::closed;
  LinkCounters counters_{};
  std::int64_t start_ns_ = 0;
  std::uint64_t next_ = 0;
};

}  // namespace mwd::drivers
