#include "drivers/modbus/rtu_link.hpp"
#include "drivers/clock.hpp"

#include <modbus/modbus-rtu.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>

#include "drivers/modbus/rtu_error_class.hpp"
#include "drivers/modbus/rtu_register_map.hpp"
#include "drivers/modbus/rtu_timing.hpp"

namespace mwd::drivers::rtu {

namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;
// receive(): the caller's deadline came before the reply's own timeouts.
constexpr int kNotYet = std::numeric_limits<int>::min();
// Pipelined polling from this rate up: at 20 Hz a frame is handed on at most
// 50 ms after its sample, and below it the wake-ups saved do not matter.
constexpr double kPipelineMinRateHz = 20.0;

void sleep_until_mono(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void set_timeout(modbus_t* ctx, int (*setter)(modbus_t*, std::uint32_t, std::uint32_t), std::int64_t ns) noexcept {
  const std::int64_t us = std::max<std::int64_t>(ns / 1000, 1000);
  setter(ctx, static_cast<std::uint32_t>(us / 1'000'000), static_cast<std::uint32_t>(us % 1'000'000));
}

// The one request the link sends: read register_count registers from
// register_address of the slave, with its CRC (low byte first).
std::array<std::uint8_t, kReadRequestBytes> read_request(const RtuLinkConfig& c) noexcept {
  const auto fc = static_cast<std::uint8_t>(c.function == ReadFunction::input_registers ? 0x04 : 0x03);
  std::array<std::uint8_t, kReadRequestBytes> req{static_cast<std::uint8_t>(c.slave_id),
                                                  fc,
                                                  static_cast<std::uint8_t>(c.register_address >> 8),
                                                  static_cast<std::uint8_t>(c.register_address & 0xFF),
                                                  static_cast<std::uint8_t>(c.register_count >> 8),
                                                  static_cast<std::uint8_t>(c.register_count & 0xFF),
                                                  0,
                                                  0};
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(req.data(), 6));
  req[6] = static_cast<std::uint8_t>(crc & 0xFF);
  req[7] = static_cast<std::uint8_t>(crc >> 8);
  return req;
}

class RtuLink final : public ToolLink {
 public:
  explicit RtuLink(const RtuLinkConfig& config)
      : cfg_(config),
        request_(read_request(config)),
        request_wire_ns_(static_cast<std::int64_t>(kReadRequestBytes * character_time_s(config.serial) * 1e9)),
        backoff_ms_(config.reconnect_min_ms) {}
  ~RtuLink() override { close(); }
  RtuLink(const RtuLink&) = delete;
  RtuLink& operator=(const RtuLink&) = delete;

  bool open(std::string& error) override {
    close();
    had_link_ = false;
    backoff_ms_ = cfg_.reconnect_min_ms;
    consecutive_timeouts_ = 0;
    if (!connect(error)) {
      set_error(error);
      state_ = LinkState::down;
      schedule_retry(monotonic_ns());  // poll() keeps trying: the adapter may be plugged in later
      return false;
    }
    state_ = LinkState::connecting;
    next_poll_ns_ = monotonic_ns();
    return true;
  }

  std::size_t poll(std::span<RawFrame> out, int max_wait_ms) noexcept override {
    const LinkState s = state_.load();
    if (out.empty() || s == LinkState::closed) return 0;
    const std::int64_t deadline = monotonic_ns() + std::max(max_wait_ms, 0) * kNsPerMs;
    const std::size_t n = poll_once(out[0], deadline);
    publish();
    return n;
  }

  std::size_t finish_in_flight(std::span<RawFrame> out, int max_wait_ms) noexcept override {
    if (out.empty() || !in_flight_ || ctx_ == nullptr) return 0;
    const int rc = receive(monotonic_ns() + std::max(max_wait_ms, 0) * kNsPerMs);
    in_flight_ = false;
    // Not complete in the time given: an unanswered request, so that polls
    // still add up to frames plus failures.
    const std::size_t n = finish(rc == kNotYet ? -ETIMEDOUT : rc, out[0], monotonic_ns());
    publish();
    return n;
  }

  void close() noexcept override {
    disconnect();
    state_ = LinkState::closed;
    publish();
  }

  LinkState state() const noexcept override { return state_.load(); }
  LinkCounters counters() const noexcept override {
    std::lock_guard lock(mutex_);
    return published_;
  }
  std::string describe() const override { return cfg_.describe(); }
  std::string last_error() const override {
    std::lock_guard lock(mutex_);
    return last_error_;
  }

 private:
  // Waits until `due` or the deadline, whichever is first; true if `due` was reached.
  static bool wait_for(std::int64_t due, std::int64_t deadline) noexcept {
    if (monotonic_ns() >= due) return true;
    sleep_until_mono(std::min(due, deadline));
    return monotonic_ns() >= due;
  }

  // Pipelined polling applies to steady polling at 20 Hz and above; a slower
  // poll, the first polls after (re)connecting and the probes of a silent
  // tool wait for their reply, so that state changes are not a period late.
  bool pipelining() const noexcept {
    return cfg_.pipeline && state_ == LinkState::up && cfg_.poll_rate_hz >= kPipelineMinRateHz;
  }

  std::size_t poll_once(RawFrame& frame, std::int64_t deadline) noexcept {
    if (ctx_ == nullptr) {  // down: reopen the device, with backoff
      if (!wait_for(next_retry_ns_, deadline)) return 0;
      std::string error;
      if (!connect(error)) {
        set_error(error);
        state_ = LinkState::down;
        schedule_retry(monotonic_ns());
        return 0;
      }
      state_ = LinkState::connecting;
      consecutive_timeouts_ = 0;
      next_poll_ns_ = monotonic_ns();
    }
    // Pacing: the configured rate, or the backoff between probes of a silent tool.
    if (!wait_for(next_due(), deadline)) return 0;

    std::size_t n = 0;
    if (in_flight_) {
      // The reply to the request sent at the previous tick: normally complete
      // by now, so reading it costs no wake-up of its own.
      const int rc = receive(deadline);
      if (rc == kNotYet) return 0;  // this call's time is up; the next one goes on
      in_flight_ = false;
      n = finish(rc, frame, deadline);
      // Gone, or now tool-offline (the next request is a probe, later).
      if (ctx_ == nullptr || monotonic_ns() < next_due()) return n;
    }

    const std::int64_t t0 = monotonic_ns();
    const bool pipelined = pipelining();
    if (n > 0 && !pipelined) return n;  // waiting for another reply needs a second slot: next call
    const std::int64_t byte_ns = cfg_.byte_timeout_ms * kNsPerMs;
    // Waiting here, the reply must start within the budget left, less one
    // byte gap, so that poll() returns by its deadline; 1 ms is the floor
    // libmodbus is given.
    const std::int64_t budget = deadline - t0 - byte_ns;
    if (!pipelined && budget < kNsPerMs) return n;
    if (cfg_.poll_rate_hz > 0.0) {
      const auto period = static_cast<std::int64_t>(1e9 / cfg_.poll_rate_hz);
      next_poll_ns_ += period;
      if (next_poll_ns_ < t0) next_poll_ns_ = t0 + period;  // late: no burst to catch up
    }

    ++c_.polls;
    if (const int err = send_request(deadline); err != 0) {
      handle_failure(classify_read_errno(-err), -err, deadline);
      return n;
    }
    if (pipelined) {
      in_flight_ = true;
      return n;
    }
    reply_.first_due = std::min(reply_.first_due, monotonic_ns() + budget);
    const int rc = receive(deadline);
    return finish(rc == kNotYet ? -ETIMEDOUT : rc, frame, deadline);
  }

  std::int64_t next_due() const noexcept { return state_ == LinkState::tool_offline ? next_probe_ns_ : next_poll_ns_; }

  // What a transaction's outcome does: a frame (returns 1), or a counted failure.
  std::size_t finish(int rc, RawFrame& frame, std::int64_t deadline) noexcept {
    if (rc == cfg_.register_count) {
      frame.mono_ns = sample_mono_ns_;
      frame.utc_ns = sample_utc_ns_;
      if (decode_registers(std::span(regs_.data(), static_cast<std::size_t>(rc)), frame) != DecodeStatus::ok) {
        ++c_.bad_frames;  // cannot happen with a validated count; counted all the same
        return 0;
      }
      frame.seq = ++seq_;
      ++c_.frames;
      consecutive_timeouts_ = 0;
      if (state_ != LinkState::up) {
        if (had_link_) ++c_.reconnects;
        had_link_ = true;
        state_ = LinkState::up;
        backoff_ms_ = cfg_.reconnect_min_ms;
      }
      return 1;
    }
    if (rc >= 0) {  // a count other than asked for; belt and braces after the byte-count check
      ++c_.bad_frames;
      resync(deadline);
      return 0;
    }
    handle_failure(classify_read_errno(-rc), -rc, deadline);
    return 0;
  }

  // One read request, as one write() on the descriptor libmodbus opened.
  // Returns 0 or -errno. The frame's time is taken here: the moment the
  // request has crossed the line is when the tool samples, whether its
  // reply is read at once or at the next tick.
  int send_request(std::int64_t deadline) noexcept {
    const int fd = modbus_get_socket(ctx_);
    const auto& req = request_;
    const std::int64_t response_ns = cfg_.response_timeout_ms * kNsPerMs;
    for (std::size_t sent = 0; sent < req.size();) {
      const ssize_t n = ::write(fd, req.data() + sent, req.size() - sent);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EAGAIN) {
        if (const int w = wait_fd(fd, POLLOUT, std::min(response_ns, deadline - monotonic_ns())); w != 0) return w;
      } else if (n < 0 && errno != EINTR) {
        return -errno;
      }
    }
    const std::int64_t sent_mono = monotonic_ns();
    sample_mono_ns_ = sent_mono + request_wire_ns_;
    sample_utc_ns_ = clock_ns(CLOCK_REALTIME) + request_wire_ns_;
    reply_.have = 0;
    reply_.want = static_cast<std::size_t>(read_response_bytes(cfg_.register_count));
    reply_.first_due = sent_mono + response_ns;
    return 0;
  }

  // Receives the reply to the request in flight, without libmodbus's
  // receive: that waits with select() and reads each part of the reply
  // (header, byte count, data) separately, about six system calls and as
  // many wake-ups when the reply arrives in pieces. The reply's length is
  // known in advance, so this is normally one read() (pipelined, the reply
  // is already there) or one ppoll() and one read(). Resumable: bytes read
  // so far stay in reply_. Returns the register count, kNotYet when the
  // caller's deadline comes before the reply's own timeouts, or -errno with
  // libmodbus's error numbers so the classification (and the messages) stay
  // the same: ETIMEDOUT, EMBBADCRC, EMBBADSLAVE, EMBBADDATA, EMBBADEXC,
  // MODBUS_ENOBASE + exception code, or a system errno.
  int receive(std::int64_t deadline) noexcept {
    const int fd = modbus_get_socket(ctx_);
    const std::int64_t byte_ns = cfg_.byte_timeout_ms * kNsPerMs;
    Reply& r = reply_;
    const std::uint8_t slave = request_[0], function = request_[1];
    bool first = true;  // first look without waiting: bytes that came before now count, however late
    while (r.have < r.want) {
      std::int64_t wait = 0, due = 0;
      if (!first) {
        const std::int64_t now = monotonic_ns();
        // The first byte within the response timeout, each later one within
        // the byte timeout; never past the caller's deadline.
        due = r.have == 0 ? r.first_due : now + byte_ns;
        if (due <= now) return -ETIMEDOUT;
        if (deadline <= now) return kNotYet;
        wait = std::min(due, deadline) - now;
      }
      // Always ppoll() before read(): with VMIN = VTIME = 0 (libmodbus's
      // termios) a read() of an empty line returns 0, as on a hang-up.
      if (const int w = wait_fd(fd, POLLIN, wait); w != 0) {
        if (w != -ETIMEDOUT) return w;
        if (first) {
          first = false;
          continue;
        }
        return monotonic_ns() >= due ? -ETIMEDOUT : kNotYet;
      }
      first = false;
      const ssize_t n = ::read(fd, r.bytes.data() + r.have, r.want - r.have);
      if (n == 0) return -ECONNRESET;  // as libmodbus reports a hung-up line
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) continue;
        return -errno;
      }
      r.have += static_cast<std::size_t>(n);
      // An exception reply is five bytes: slave, function | 0x80, code, CRC.
      if (r.have >= 2 && r.bytes[0] == slave && r.bytes[1] == (function | 0x80)) r.want = 5;
    }
    const auto& b = r.bytes;
    const std::size_t want = r.want;
    // The checks in libmodbus's order: slave, CRC, exception, function, byte count.
    if (b[0] != slave) return -EMBBADSLAVE;
    const std::uint16_t got = static_cast<std::uint16_t>(b[want - 2] | (b[want - 1] << 8));
    if (crc16(std::span<const std::uint8_t>(b.data(), want - 2)) != got) return -EMBBADCRC;
    if (b[1] == (function | 0x80)) return b[2] >= 1 && b[2] <= 11 ? -(MODBUS_ENOBASE + b[2]) : -EMBBADEXC;
    if (b[1] != function || b[2] != 2 * cfg_.register_count) return -EMBBADDATA;
    for (int i = 0; i < cfg_.register_count; ++i) {
      const auto k = static_cast<std::size_t>(3 + 2 * i);
      regs_[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>((b[k] << 8) | b[k + 1]);
    }
    return cfg_.register_count;
  }

  // 0 when fd is ready for `events`, else -ETIMEDOUT or -errno (a hung-up or failed device).
  static int wait_fd(int fd, short events, std::int64_t timeout_ns) noexcept {
    while (true) {
      if (timeout_ns < 0) return -ETIMEDOUT;  // 0: look once without waiting
      const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
      pollfd p{fd, events, 0};
      const std::int64_t t0 = monotonic_ns();
      const int r = ::ppoll(&p, 1, &ts, nullptr);
      if (r > 0) {
        if (p.revents & events) return 0;  // readable data first, even on a hang-up
        return p.revents & POLLNVAL ? -EBADF : -EIO;
      }
      if (r == 0) return -ETIMEDOUT;
      if (errno != EINTR) return -errno;
      timeout_ns -= monotonic_ns() - t0;
    }
  }

  void handle_failure(ReadFailure f, int err, std::int64_t deadline) noexcept {
    if (f != ReadFailure::timeout) {
      consecutive_timeouts_ = 0;
      if (state_ == LinkState::tool_offline) state_ = LinkState::connecting;  // it is talking again
    }
    switch (f) {
      case ReadFailure::timeout:
        ++c_.timeouts;
        modbus_flush(ctx_);  // a late reply must not be taken for the next one
        if (++consecutive_timeouts_ >= cfg_.offline_after_timeouts) {
          if (state_ != LinkState::tool_offline) set_error_text("no reply from slave ", cfg_.slave_id, "");
          state_ = LinkState::tool_offline;
          next_probe_ns_ = monotonic_ns() + backoff_ms_ * kNsPerMs;
          grow_backoff();
        }
        break;
      case ReadFailure::crc:
        ++c_.crc_errors;
        resync(deadline);
        break;
      case ReadFailure::exception:
        ++c_.exceptions;
        set_error_text("exception reply: ", -1, modbus_strerror(err));
        break;
      case ReadFailure::bad_reply:
        ++c_.bad_frames;
        resync(deadline);
        break;
      case ReadFailure::link_lost:
        set_error_text("device lost: ", -1, modbus_strerror(err));
        disconnect();
        state_ = LinkState::down;
        schedule_retry(monotonic_ns());
        break;
    }
  }

  // After a garbled reply, let the rest of it arrive (a few character times,
  // within the deadline), then drop everything received: the next request
  // starts on a quiet line.
  void resync(std::int64_t deadline) noexcept {
    const auto quiet = static_cast<std::int64_t>(std::max(2.0 * frame_silence_s(cfg_.serial), 2e-3) * 1e9);
    sleep_until_mono(std::min(monotonic_ns() + quiet, deadline));
    modbus_flush(ctx_);
  }

  bool connect(std::string& error) noexcept {
    disconnect();
    modbus_t* ctx = modbus_new_rtu(cfg_.device.c_str(), cfg_.serial.baud, cfg_.serial.parity, cfg_.serial.data_bits,
                                   cfg_.serial.stop_bits);
    if (ctx == nullptr) return fail(error, "rtu.device " + cfg_.device + ": ", errno);
    modbus_set_slave(ctx, cfg_.slave_id);
    // No libmodbus recovery: its LINK mode sleeps a whole response timeout on
    // every timeout and its PROTOCOL mode does so on a bad reply, either of
    // which would break poll()'s time bound. The link resynchronises itself.
    modbus_set_error_recovery(ctx, MODBUS_ERROR_RECOVERY_NONE);
    set_timeout(ctx, modbus_set_response_timeout, cfg_.response_timeout_ms * kNsPerMs);
    set_timeout(ctx, modbus_set_byte_timeout, cfg_.byte_timeout_ms * kNsPerMs);
    if (modbus_connect(ctx) == -1) {
      const int err = errno;
      modbus_free(ctx);
      return fail(error, "cannot open " + cfg_.device + ": ", err);
    }
    // Serial mode only after connect: before it libmodbus has no descriptor.
    if (cfg_.rs485 && modbus_rtu_set_serial_mode(ctx, MODBUS_RTU_RS485) == -1) {
      const int err = errno;
      modbus_close(ctx);
      modbus_free(ctx);
      return fail(error, "rtu.rs485: cannot set RS-485 mode on " + cfg_.device + ": ", err);
    }
    modbus_flush(ctx);
    ctx_ = ctx;
    return true;
  }

  static bool fail(std::string& error, const std::string& what, int err) noexcept {
    try {
      error = what + modbus_strerror(err);
    } catch (...) {
    }
    return false;
  }

  void disconnect() noexcept {
    in_flight_ = false;  // its reply, if any, goes with the descriptor
    if (ctx_ == nullptr) return;
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }

  void schedule_retry(std::int64_t now) noexcept {
    next_retry_ns_ = now + backoff_ms_ * kNsPerMs;
    grow_backoff();
  }
  void grow_backoff() noexcept { backoff_ms_ = std::min(backoff_ms_ * 2, cfg_.reconnect_max_ms); }

  void set_error(const std::string& e) noexcept {
    std::lock_guard lock(mutex_);
    try {
      last_error_ = e;
    } catch (...) {
    }
  }
  void set_error_text(const char* what, int number, const char* detail) noexcept {
    try {
      std::string e = what;
      if (number >= 0) e += std::to_string(number);
      e += detail;
      set_error(e);
    } catch (...) {
    }
  }

  void publish() noexcept {
    std::lock_guard lock(mutex_);
    published_ = c_;
  }

  const RtuLinkConfig cfg_;
  modbus_t* ctx_ = nullptr;
  std::atomic<LinkState> state_{LinkState::closed};
  LinkCounters c_;  // the poll thread's own; published_ is the readers' copy
  std::array<std::uint16_t, kMapRegisters> regs_{};
  // The reply being received; when pipelined it is read at the next tick.
  struct Reply {
    std::array<std::uint8_t, static_cast<std::size_t>(read_response_bytes(kMapRegisters))> bytes{};
    std::size_t have = 0, want = 0;
    std::int64_t first_due = 0;  // its first byte is late after this (CLOCK_MONOTONIC)
  } reply_;
  bool in_flight_ = false;  // a pipelined request whose reply has not been read
  // The read request never changes: slave, function, address, count, CRC.
  const std::array<std::uint8_t, kReadRequestBytes> request_;
  const std::int64_t request_wire_ns_;  // the request's time on the line
  std::int64_t sample_mono_ns_ = 0;     // when the tool received the request
  std::int64_t sample_utc_ns_ = 0;
  std::uint64_t seq_ = 0;
  bool had_link_ = false;  // a frame has arrived since open(): later recoveries count as reconnects
  int backoff_ms_;
  int consecutive_timeouts_ = 0;
  std::int64_t next_poll_ns_ = 0;
  std::int64_t next_probe_ns_ = 0;
  std::int64_t next_retry_ns_ = 0;

  mutable std::mutex mutex_;
  LinkCounters published_;
  std::string last_error_;
};

}  // namespace

std::unique_ptr<ToolLink> make_rtu_link(const RtuLinkConfig& config) {
  config.validate();
  return std::make_unique<RtuLink>(config);
}

}  // namespace mwd::drivers::rtu
