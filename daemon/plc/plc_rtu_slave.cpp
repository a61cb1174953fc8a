#include "daemon/plc/plc_rtu_slave.hpp"

#include <fcntl.h>
#include <modbus/modbus.h>
#include <sys/epoll.h>
#include <sys/ioctl.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "daemon/base/log.hpp"
#include "daemon/plc/modbus_request.hpp"
#include "text/errno_text.hpp"

namespace mwd::daemon::plc {

namespace {
constexpr std::size_t kMaxPendingOut = 4096;
}

std::int64_t rtu_silence_ns(const PlcRtuConfig& c) noexcept {
  const int bits_per_char = 1 + c.data_bits + (c.parity == 'N' ? 0 : 1) + c.stop_bits;
  const double t35 = 3.5 * bits_per_char / static_cast<double>(c.baud) * 1e9;
  return std::max<std::int64_t>(static_cast<std::int64_t>(t35), 5'000'000);
}

PlcRtuSlave::PlcRtuSlave(EventLoop& loop, const PlcRtuConfig& config, const ImageSource& image, PlcCounters& counters)
    : loop_(loop),
      config_(config),
      image_(image),
      counters_(counters),
      framer_(rtu_silence_ns(config)),
      silence_ns_(rtu_silence_ns(config)) {}

PlcRtuSlave::~PlcRtuSlave() { close(); }

std::int64_t PlcRtuSlave::now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void PlcRtuSlave::open() {
  ctx_ = modbus_new_rtu(config_.device.c_str(), config_.baud, config_.parity, config_.data_bits, config_.stop_bits);
  if (!ctx_) throw std::runtime_error("plc_rtu: cannot use " + config_.device + ": " + modbus_strerror(errno));
  modbus_set_slave(ctx_, config_.slave_id);
  if (modbus_connect(ctx_) != 0) {
    const std::string why = modbus_strerror(errno);
    modbus_free(ctx_);
    ctx_ = nullptr;
    throw std::runtime_error("plc_rtu: cannot open " + config_.device + ": " + why);
  }
  if (config_.rs485 && modbus_rtu_set_serial_mode(ctx_, MODBUS_RTU_RS485) != 0) {
    const std::string why = modbus_strerror(errno);
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
    throw std::runtime_error("plc_rtu: cannot switch " + config_.device + " to RS-485 mode: " + why);
  }
  fd_ = modbus_get_socket(ctx_);
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  ::fcntl(fd_, F_SETFD, FD_CLOEXEC);
  loop_.add(fd_, EPOLLIN, [this](std::uint32_t ev) { on_readable(ev); });
  silence_timer_fd_ = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (silence_timer_fd_ < 0) throw std::runtime_error(std::string("plc_rtu: timerfd: ") + text::errno_text(errno));
  loop_.add(silence_timer_fd_, EPOLLIN, [this](std::uint32_t) { on_silence(); });
  resume_timer_fd_ = loop_.add_timer(1.0, [this] {
    if (paused_ && fd_ >= 0) {
      paused_ = false;
      loop_.modify(fd_, want_write_ ? (EPOLLIN | EPOLLOUT) : EPOLLIN);
    }
  });
}

void PlcRtuSlave::close() noexcept {
  if (resume_timer_fd_ >= 0) {
    loop_.remove(resume_timer_fd_);
    resume_timer_fd_ = -1;
  }
  if (silence_timer_fd_ >= 0) {
    loop_.remove(silence_timer_fd_);
    ::close(silence_timer_fd_);
    silence_timer_fd_ = -1;
  }
  if (fd_ >= 0) {
    loop_.remove(fd_);
    fd_ = -1;
  }
  if (ctx_) {
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }
}

void PlcRtuSlave::on_readable(std::uint32_t events) noexcept {
  if (events & EPOLLOUT) write_some();
  if (!(events & (EPOLLIN | EPOLLHUP | EPOLLERR))) return;
  std::uint8_t buf[512];
  const ssize_t n = ::read(fd_, buf, sizeof buf);
  if (n <= 0) {
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
    // A pty whose other end is closed reports HUP until it is reopened: keep
    // serving but stop spinning on it.
    log::limited(log::Level::warning, "plc-rtu-read",
                 "plc_rtu: " + config_.device + ": " + (n == 0 ? "hung up" : text::errno_text(errno)));
    if (events & EPOLLHUP) {
      paused_ = true;  // watched again by the resume timer
      loop_.modify(fd_, 0);
    }
    return;
  }
  std::span<const std::uint8_t> in(buf, static_cast<std::size_t>(n));
  const std::int64_t now = now_ns();
  const std::uint64_t discarded_before = framer_.discarded_bytes();
  while (!in.empty()) {
    const RtuFramer::Result r = framer_.push(in, now);
    in = in.subspan(r.consumed);
    if (r.event == RtuEvent::frame) {
      if (framer_.frame_is_request()) answer(framer_.frame());  // a reply is another slave's (or our echo)
    } else if (r.event == RtuEvent::bad_crc && framer_.frame()[0] == config_.slave_id) {
      ++counters_.rtu_crc_errors;
      log::limited(log::Level::warning, "plc-rtu-crc", "plc_rtu: request with a bad CRC ignored");
    }
  }
  counters_.rtu_discarded += framer_.discarded_bytes() - discarded_before;
  if (framer_.buffered() && silence_timer_fd_ >= 0) {  // look again once the line is quiet
    const std::int64_t at = silence_ns_ + 1'000'000;
    itimerspec its{};
    its.it_value.tv_sec = static_cast<time_t>(at / 1'000'000'000);
    its.it_value.tv_nsec = static_cast<long>(at % 1'000'000'000);
    ::timerfd_settime(silence_timer_fd_, 0, &its, nullptr);
  }
}

void PlcRtuSlave::on_silence() noexcept {
  std::uint64_t ticks = 0;
  if (::read(silence_timer_fd_, &ticks, sizeof ticks) != sizeof ticks) return;
  int waiting = 0;  // bytes not read yet: the line was not quiet after all (read, then re-armed)
  if (fd_ < 0 || (::ioctl(fd_, FIONREAD, &waiting) == 0 && waiting > 0)) return;
  const std::uint64_t discarded_before = framer_.discarded_bytes();
  if (framer_.at_silence() == RtuEvent::frame && framer_.frame_is_request()) answer(framer_.frame());
  counters_.rtu_discarded += framer_.discarded_bytes() - discarded_before;
}

void PlcRtuSlave::answer(std::span<const std::uint8_t> adu) noexcept {
  const std::uint8_t address = adu[0];
  if (address != config_.slave_id) return;  // another slave's traffic, or a broadcast (never answered)
  std::uint8_t reply[1 + kMaxPdu + 2];
  bool exception = false;
  const std::size_t pdu_len = answer_request(
      adu.subspan(1, adu.size() - 3), [this](RegisterImage& img) { image_.build(img); }, reply + 1, exception);
  reply[0] = address;
  const std::uint16_t crc = crc16({reply, 1 + pdu_len});
  reply[1 + pdu_len] = static_cast<std::uint8_t>(crc & 0xFF);
  reply[2 + pdu_len] = static_cast<std::uint8_t>(crc >> 8);
  ++counters_.requests;
  if (exception) ++counters_.exceptions;
  if (out_.size() - out_off_ + pdu_len + 3 > kMaxPendingOut) {
    log::limited(log::Level::warning, "plc-rtu-write", "plc_rtu: serial output is stuck; reply dropped");
    return;
  }
  out_.append(reinterpret_cast<const char*>(reply), pdu_len + 3);
  write_some();
}

void PlcRtuSlave::write_some() noexcept {
  while (out_off_ < out_.size()) {
    const ssize_t n = ::write(fd_, out_.data() + out_off_, out_.size() - out_off_);
    if (n > 0) {
      out_off_ += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) {
      log::limited(log::Level::warning, "plc-rtu-write", "plc_rtu: " + config_.device + ": " + text::errno_text(errno));
      out_.clear();
      out_off_ = 0;
    } else if (!want_write_) {
      want_write_ = true;
      loop_.modify(fd_, EPOLLIN | EPOLLOUT);
    }
    return;
  }
  out_.clear();
  out_off_ = 0;
  if (want_write_) {
    want_write_ = false;
    loop_.modify(fd_, EPOLLIN);
  }
}

}  // namespace mwd::daemon::plc
