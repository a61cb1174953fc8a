#include "drivers/can/can_link.hpp"
#include "drivers/clock.hpp"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <utility>

#include "drivers/can/error_frame.hpp"

namespace mwd::drivers::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFirstBackoffNs = 100 * kMs;
constexpr std::int64_t kMaxBackoffNs = 2000 * kMs;
constexpr int kTxRetryBudgetMs = 20;  // an ENOBUFS retry never holds a poll longer than this

void sleep_until(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

int wait_ms(std::int64_t from, std::int64_t until) noexcept {
  if (until <= from) return 0;
  const std::int64_t ms = (until - from + kMs - 1) / kMs;
  return static_cast<int>(std::min<std::int64_t>(ms, std::numeric_limits<int>::max()));
}

std::string hex3(std::uint32_t id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03x", id);
  return buf;
}

}  // namespace

SocketCanLink::SocketCanLink(CanLinkConfig config)
    : config_((config.validate(), std::move(config))),
      codec_(config_),
      pairer_(static_cast<std::int64_t>(config_.pair_timeout_ms) * kMs, config_.temperature),
      period_ns_(static_cast<std::int64_t>(1e9 / config_.poll_rate_hz)),
      heartbeat_timeout_ns_(static_cast<std::int64_t>(config_.heartbeat_timeout_ms) * kMs) {
  socket_options_.receive_ids = {config_.tpdo1(), config_.heartbeat(), config_.emcy()};
  if (!config_.fd) socket_options_.receive_ids.push_back(config_.tpdo2());
  socket_options_.error_mask = default_error_mask(config_.bus_error_frames);
  socket_options_.fd = config_.fd;
}

std::string SocketCanLink::describe() const {
  return "can " + config_.interface + " node " + std::to_string(config_.node_id) + (config_.fd ? " fd" : "");
}

void SocketCanLink::set_error(std::string text) noexcept { last_error_ = std::move(text); }

bool SocketCanLink::open(std::string& error) {
  close();
  opened_ = true;
  const std::int64_t now = monotonic_ns();
  backoff_ns_ = kFirstBackoffNs;
  const IoStatus s = socket_.open(config_.interface, socket_options_);
  if (s != IoStatus::ok) {
    set_error(socket_.last_error());
    error = describe() + ": " + last_error_;
    state_ = LinkState::down;
    next_retry_ns_ = now + backoff_ns_;
    return false;
  }
  last_drop_total_ = 0;
  last_heartbeat_ns_ = now;
  next_sync_ns_ = now;
  state_ = LinkState::connecting;
  last_error_.clear();
  return true;
}

void SocketCanLink::close() noexcept {
  socket_.close();
  pairer_.clear();
  opened_ = false;
  bus_off_ = false;
  tool_state_.reset();
  any_frame_ = false;
  state_ = LinkState::closed;
}

void SocketCanLink::go_down(std::int64_t now) noexcept {
  set_error(socket_.last_error().empty() ? "interface " + config_.interface + " is down" : socket_.last_error());
  socket_.close();
  const std::uint32_t dropped = pairer_.pending();
  counters_.unpaired_dropped += dropped;  // halves that can no longer be paired
  pairer_.clear();
  tool_state_.reset();
  state_ = LinkState::down;
  backoff_ns_ = kFirstBackoffNs;
  next_retry_ns_ = now + backoff_ns_;
}

bool SocketCanLink::try_reopen(std::int64_t now) noexcept {
  // open() re-resolves the interface name to its (possibly new) ifindex.
  const IoStatus s = socket_.open(config_.interface, socket_options_);
  if (s != IoStatus::ok) {
    set_error(socket_.last_error());
    backoff_ns_ = std::min(backoff_ns_ * 2, kMaxBackoffNs);
    next_retry_ns_ = now + backoff_ns_;
    return false;
  }
  ++counters_.reconnects;
  last_drop_total_ = 0;
  last_heartbeat_ns_ = now;  // the heartbeat timeout starts again from here
  next_sync_ns_ = now;
  bus_off_ = false;
  state_ = LinkState::connecting;
  set_error("");
  return true;
}

void SocketCanLink::send(const CanFrame& f, std::int64_t now) noexcept {
  const std::uint64_t retries_before = tx_.retries;
  const std::uint64_t errors_before = tx_.errors;
  const IoStatus s = socket_.send(f, kTxRetryBudgetMs, tx_);
  counters_.tx_retries += tx_.retries - retries_before;
  counters_.tx_errors += tx_.errors - errors_before;
  if (s == IoStatus::down)
    go_down(now);
  else if (s != IoStatus::ok)
    set_error(socket_.last_error());
}

void SocketCanLink::handle_error_frame(const ReceivedFrame& rx) noexcept {
  ++counters_.bus_errors;
  const ErrorFrameReport r = decode_error_frame(rx.frame.id, rx.frame.payload());
  if (r.bus_off) bus_off_ = true;
  if (r.restarted || r.back_to_active) bus_off_ = false;
  try {
    set_error("CAN controller: " + r.describe());
  } catch (...) {
  }
}

void SocketCanLink::handle(const ReceivedFrame& rx, std::span<RawFrame> out, std::size_t& n,
                           std::int64_t now) noexcept {
  if (rx.has_drop_count) {
    counters_.kernel_drops +=
        static_cast<std::uint32_t>(rx.kernel_drops - last_drop_total_);  // wraps as the kernel's does
    last_drop_total_ = rx.kernel_drops;
  }
  if (rx.is_error) {
    handle_error_frame(rx);
    return;
  }
  bus_off_ = false;  // a frame was received: the controller is on the bus
  const DecodedMessage m = codec_.decode_from_tool(rx.frame);
  if (m.status != DecodeStatus::ok) {
    ++counters_.bad_frames;
    try {
      set_error("bad frame " + hex3(rx.frame.id) + " (" + std::to_string(rx.frame.len) +
                " bytes): " + to_string(m.status));
    } catch (...) {
    }
    return;
  }
  const ReceiveTime at{rx.mono_ns, rx.utc_ns};
  switch (m.kind) {
    case MessageKind::heartbeat:
      ++counters_.heartbeats;
      last_heartbeat_ns_ = now;
      tool_state_ = m.nmt_state;
      if (config_.send_nmt_start && (m.nmt_state == NmtState::boot_up || m.nmt_state == NmtState::pre_operational))
        send(codec_.nmt(NmtCommand::start, codec_.node()), now);
      return;
    case MessageKind::emcy:
      ++emcy_count_;
      try {
        char buf[64];
        std::snprintf(buf, sizeof buf, "EMCY code 0x%04x register 0x%02x", m.emcy_code, m.emcy_register);
        set_error(buf);
      } catch (...) {
      }
      return;
    case MessageKind::gravity_half:
    case MessageKind::field_half: {
      RawFrame f;
      const bool g = m.kind == MessageKind::gravity_half;
      const OfferResult r =
          pairer_.offer(g ? Half::gravity : Half::field, g ? m.g : m.h, m.counter, m.temperature_byte, at, f);
      counters_.unpaired_dropped += r.dropped;
      if (!r.complete) return;
      f.seq = ++counters_.frames;
      out[n++] = f;
      last_frame_ns_ = now;
      any_frame_ = true;
      return;
    }
    case MessageKind::full_sample: {
      RawFrame f;
      f.mono_ns = at.mono_ns;
      f.utc_ns = at.utc_ns;
      f.g = m.g;
      f.h = m.h;
      f.counter = m.counter;
      f.temperature = m.temperature;
      f.seq = ++counters_.frames;
      out[n++] = f;
      last_frame_ns_ = now;
      any_frame_ = true;
      return;
    }
    default: ++counters_.bad_frames; return;
  }
}

void SocketCanLink::update_state(std::int64_t now) noexcept {
  LinkState next;
  if (!opened_)
    next = LinkState::closed;
  else if (!socket_.is_open() || bus_off_)
    next = LinkState::down;
  else if (now - last_heartbeat_ns_ > heartbeat_timeout_ns_)
    next = LinkState::tool_offline;
  else {
    // Up only when the tool is operational (not booting or stopped) and a frame is recent.
    const bool operational = !tool_state_ || *tool_state_ == NmtState::operational;
    const bool recent_frame = any_frame_ && now - last_frame_ns_ <= heartbeat_timeout_ns_;
    next = operational && recent_frame ? LinkState::up : LinkState::connecting;
  }
  if (next == LinkState::tool_offline && state_ != LinkState::tool_offline) {
    ++counters_.timeouts;
    tool_state_.reset();
    set_error("no heartbeat from node " + std::to_string(config_.node_id) + " for " +
              std::to_string(config_.heartbeat_timeout_ms) + " ms");
  }
  state_ = next;
}

std::size_t SocketCanLink::poll(std::span<RawFrame> out, int max_wait_ms) noexcept {
  if (!opened_) return 0;
  const std::int64_t start = monotonic_ns();
  const std::int64_t deadline = start + static_cast<std::int64_t>(std::max(max_wait_ms, 0)) * kMs;

  if (!socket_.is_open()) {
    // Down: one reopen attempt when the backoff is due, otherwise sleep
    // towards it (never past max_wait_ms).
    if (start >= next_retry_ns_ && try_reopen(start)) {
      update_state(start);
    } else {
      sleep_until(std::min(next_retry_ns_, deadline));
      return 0;
    }
  }

  std::size_t n = 0;
  bool synced = false;
  for (;;) {
    std::int64_t now = monotonic_ns();
    if (!synced && now >= next_sync_ns_) {
      // One SYNC per call at most: that is the "one poll period of work".
      send(codec_.sync(), now);
      if (!socket_.is_open()) break;
      ++counters_.polls;
      next_sync_ns_ += period_ns_;
      if (next_sync_ns_ <= now) next_sync_ns_ = now + period_ns_;  // late: do not burst to catch up
      synced = true;
    }
    counters_.unpaired_dropped += pairer_.expire(now);
    update_state(now);
    if (n == out.size() || now >= deadline) break;
    // Wake for whichever comes first: the caller's deadline, the next SYNC
    // (which ends this call), or a pending half's pairing timeout.
    std::int64_t wake = std::min(deadline, next_sync_ns_);
    const std::int64_t pair_deadline = pairer_.next_deadline();  // INT64_MAX when nothing is pending
    if (pair_deadline < wake) wake = pair_deadline + 1;          // expire() drops strictly after the timeout
    if (n > 0) wake = now;  // frames in hand: drain what is queued, then return them
    ReceivedFrame rx;
    const IoStatus s = socket_.receive(rx, wait_ms(now, wake));
    now = monotonic_ns();
    if (s == IoStatus::ok) {
      handle(rx, out, n, now);
      if (!socket_.is_open()) break;
      continue;
    }
    if (s == IoStatus::down) {
      go_down(now);
      break;
    }
    if (s == IoStatus::error) {
      ++counters_.bad_frames;
      set_error(socket_.last_error());
      continue;
    }
    // would_block: the wait ended
    if (n > 0 || now >= next_sync_ns_ || now >= deadline) {
      counters_.unpaired_dropped += pairer_.expire(now);
      update_state(now);
      break;
    }
  }
  return n;
}

std::unique_ptr<ToolLink> make_can_link(const CanLinkConfig& config) { return std::make_unique<SocketCanLink>(config); }

}  // namespace mwd::drivers::can
