#include "drivers/sim/simulated_link.hpp"
#include "drivers/clock.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace mwd::drivers {

void SimulatedLinkConfig::validate() const {
  model.validate();
  if (!(rate_hz > 0.0 && rate_hz <= 10'000'000.0)) throw std::invalid_argument("sim.rate_hz must be in (0, 1e7]");
}

SimulatedLink::SimulatedLink(SimulatedLinkConfig config) : config_(std::move(config)), model_(config_.model) {
  config_.validate();
}

bool SimulatedLink::open(std::string&) {
  start_ns_ = clock_ns(CLOCK_MONOTONIC);
  next_ = 0;
  state_ = LinkState::up;
  return true;
}

void SimulatedLink::close() noexcept { state_ = LinkState::closed; }

std::string SimulatedLink::describe() const {
  return "simulated tool (in-process) at " + std::to_string(static_cast<long>(config_.rate_hz)) + " Hz";
}

Attitude SimulatedLink::truth_of(std::uint64_t seq) const noexcept {
  return model_.truth_at(static_cast<double>(seq) / config_.rate_hz);
}

std::size_t SimulatedLink::poll(std::span<RawFrame> out, int max_wait_ms) noexcept {
  if (state_ != LinkState::up || out.empty()) return 0;
  const double period_ns = 1e9 / config_.rate_hz;
  std::int64_t now = clock_ns(CLOCK_MONOTONIC);
  auto due = [&] { return static_cast<std::uint64_t>(static_cast<double>(now - start_ns_) / period_ns) + 1; };
  if (due() <= next_) {
    // Sleep until the next sample is due, but never past max_wait_ms.
    const auto wait_ns = static_cast<std::int64_t>(static_cast<double>(next_) * period_ns) - (now - start_ns_);
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(wait_ns, max_wait_ms * 1'000'000LL)));
    now = clock_ns(CLOCK_MONOTONIC);
    if (due() <= next_) return 0;
  }
  const std::int64_t utc = clock_ns(CLOCK_REALTIME);
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(due() - next_, out.size()));
  for (std::size_t i = 0; i < n; ++i) {
    const sim::SimSample s = model_.sample(static_cast<double>(next_) / config_.rate_hz);
    RawFrame& f = out[i];
    f.mono_ns = now;
    f.utc_ns = utc;
    f.seq = next_;
    f.g = s.g;
    f.h = s.h;
    f.counter = static_cast<std::uint8_t>(next_ & 0xFF);
    f.status = 0;
    f.temperature = config_.temperature ? temperature_to_wire(s.temperature_c) : kNoTemperature;
    ++next_;
  }
  counters_.frames += n;
  counters_.polls += n;
  return n;
}

}  // namespace mwd::drivers
