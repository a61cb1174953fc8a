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
#include <mutex>
#include <string>

#include "drivers/modbus/rtu_error_class.hpp"
#include "drivers/modbus/rtu_register_map.hpp"
#include "drivers/modbus/rtu_timing.hpp"

namespace mwd::drivers::rtu {

namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;


void sleep_until_mono(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000), static_cast<long>(t_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void set_timeout(modbus_t* ctx, int (*setter)(modbus_t*, std::uint32_t, std::uint32_t), std::int64_t ns) noexcept {
  const std::int64_t us = std::max<std::int64_t>(ns / 1000, 1000);
  setter(ctx, static_cast<std::uint32_t>(us / 1'000'000), static_cast<std::uint32_t>(us % 1'000'000));
}

class RtuLink final : public ToolLink {
 public:
  explicit RtuLink(const RtuLinkConfig& config) : cfg_(config), backoff_ms_(config.reconnect_min_ms) {}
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
    const std::int64_t due = state_ == LinkState::tool_offline ? next_probe_ns_ : next_poll_ns_;
    if (!wait_for(due, deadline)) return 0;

    const std::int64_t t0 = monotonic_ns();
    const std::int64_t byte_ns = cfg_.byte_timeout_ms * kNsPerMs;
    // The reply must start within the budget left, less one byte gap, so that
    // poll() returns by its deadline; 1 ms is the floor libmodbus is given.
    const std::int64_t budget = deadline - t0 - byte_ns;
    if (budget < kNsPerMs) return 0;
    if (cfg_.poll_rate_hz > 0.0) {
      const auto period = static_cast<std::int64_t>(1e9 / cfg_.poll_rate_hz);
      next_poll_ns_ += period;
      if (next_poll_ns_ < t0) next_poll_ns_ = t0 + period;  // late: no burst to catch up
    }

    ++c_.polls;
    const int rc = transact(std::min(budget, cfg_.response_timeout_ms * kNsPerMs), byte_ns, deadline);
    const int err = rc < 0 ? -rc : 0;
    if (rc == cfg_.register_count) {
      frame.mono_ns = monotonic_ns();
      frame.utc_ns = clock_ns(CLOCK_REALTIME);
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
    if (rc >= 0) {  // libmodbus checks the quantity; this is belt and braces
      ++c_.bad_frames;
      resync(deadline);
      return 0;
    }
    handle_failure(classify_read_errno(err), err, deadline);
    return 0;
  }

  // One read transaction on the descriptor libmodbus opened, without
  // libmodbus's receive: it waits with select() and reads each part of the
  // reply (header, byte count, data) separately, about six system calls and
  // as many wake-ups when the reply arrives in pieces. Here the request is
  // one write() and the reply, whose length is known in advance, is
  // normally one ppoll() and one read(). Returns the register count, or
  // -errno with libmodbus's error numbers so the classification (and the
  // messages) stay the same: ETIMEDOUT, EMBBADCRC, EMBBADSLAVE, EMBBADDATA,
  // EMBBADEXC, MODBUS_ENOBASE + exception code, or a system errno.
  int transact(std::int64_t first_byte_ns, std::int64_t byte_ns, std::int64_t deadline) noexcept {
    const int fd = modbus_get_socket(ctx_);
    const auto fc = static_cast<std::uint8_t>(cfg_.function == ReadFunction::input_registers ? 0x04 : 0x03);
    std::array<std::uint8_t, 8> req{static_cast<std::uint8_t>(cfg_.slave_id), fc,
                                    static_cast<std::uint8_t>(cfg_.register_address >> 8),
                                    static_cast<std::uint8_t>(cfg_.register_address & 0xFF),
                                    static_cast<std::uint8_t>(cfg_.register_count >> 8),
                                    static_cast<std::uint8_t>(cfg_.register_count & 0xFF), 0, 0};
    const std::uint16_t crc = crc16(std::span<const std::uint8_t>(req.data(), 6));
    req[6] = static_cast<std::uint8_t>(crc & 0xFF);  // Modbus sends the CRC low byte first
    req[7] = static_cast<std::uint8_t>(crc >> 8);
    for (std::size_t sent = 0; sent < req.size();) {
      const ssize_t n = ::write(fd, req.data() + sent, req.size() - sent);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EAGAIN) {
        if (const int w = wait_fd(fd, POLLOUT, std::min(first_byte_ns, deadline - monotonic_ns())); w != 0) return w;
      } else if (n < 0 && errno != EINTR) {
        return -errno;
      }
    }

    std::array<std::uint8_t, static_cast<std::size_t>(read_response_bytes(kMapRegisters))> rsp{};
    std::size_t want = static_cast<std::size_t>(read_response_bytes(cfg_.register_count));
    std::size_t have = 0;
    const std::int64_t first_due = monotonic_ns() + first_byte_ns;
    while (have < want) {
      const std::int64_t now = monotonic_ns();
      // The first byte within the response timeout, each later one within the
      // byte timeout; never past the poll's deadline.
      const std::int64_t wait = std::min(have == 0 ? first_due - now : byte_ns, deadline - now);
      if (const int w = wait_fd(fd, POLLIN, wait); w != 0) return w;
      const ssize_t n = ::read(fd, rsp.data() + have, want - have);
      if (n == 0) return -ECONNRESET;  // as libmodbus reports a hung-up line
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) continue;
        return -errno;
      }
      have += static_cast<std::size_t>(n);
      // An exception reply is five bytes: slave, function | 0x80, code, CRC.
      if (have >= 2 && rsp[0] == req[0] && rsp[1] == (fc | 0x80)) want = 5;
    }
    // The checks in libmodbus's order: slave, CRC, exception, function, byte count.
    if (rsp[0] != req[0]) return -EMBBADSLAVE;
    const std::uint16_t got = static_cast<std::uint16_t>(rsp[want - 2] | (rsp[want - 1] << 8));
    if (crc16(std::span<const std::uint8_t>(rsp.data(), want - 2)) != got) return -EMBBADCRC;
    if (rsp[1] == (fc | 0x80)) return rsp[2] >= 1 && rsp[2] <= 11 ? -(MODBUS_ENOBASE + rsp[2]) : -EMBBADEXC;
    if (rsp[1] != fc || rsp[2] != 2 * cfg_.register_count) return -EMBBADDATA;
    for (int i = 0; i < cfg_.register_count; ++i) {
      const auto k = static_cast<std::size_t>(3 + 2 * i);
      regs_[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>((rsp[k] << 8) | rsp[k + 1]);
    }
    return cfg_.register_count;
  }

  // 0 when fd is ready for `events`, else -ETIMEDOUT or -errno (a hung-up or failed device).
  static int wait_fd(int fd, short events, std::int64_t timeout_ns) noexcept {
    while (true) {
      if (timeout_ns <= 0) return -ETIMEDOUT;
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
