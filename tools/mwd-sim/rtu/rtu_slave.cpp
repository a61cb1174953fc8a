#include "tools/mwd-sim/rtu/rtu_slave.hpp"

#include <modbus/modbus-rtu.h>
#include <poll.h>
#include <sys/select.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "drivers/modbus/rtu_register_map.hpp"

namespace mwd::sim {

namespace rtu = mwd::drivers::rtu;

RtuSlave::RtuSlave(const RtuSimOptions& options, ToolModel& model, TruthLog* truth_log,
                   std::chrono::steady_clock::time_point start)
    : options_(options),
      start_(start),
      model_(model),
      truth_log_(truth_log),
      noise_rng_(model.config().seed ^ 0x5a5a5a5au) {
  const std::string path = options.device.empty() ? std::string("/dev/null") : options.device;
  ctx_ = modbus_new_rtu(path.c_str(), options.baud, options.parity, 8, options.stop_bits);
  if (ctx_ == nullptr)
    throw std::invalid_argument(std::string("libmodbus refuses the line settings: ") + modbus_strerror(errno));
  modbus_set_slave(ctx_, options.slave_id);
  modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
  modbus_set_byte_timeout(ctx_, 0, 50000);
  // serve_once() waits with poll() first; this only bounds a stalled request.
  modbus_set_indication_timeout(ctx_, 0, 200000);
  const auto base = static_cast<unsigned>(options.register_address);
  map_ = modbus_mapping_new_start_address(0, 0, 0, 0, base, rtu::kMapRegisters, base, rtu::kMapRegisters);
  if (map_ == nullptr) {
    modbus_free(ctx_);
    throw std::runtime_error("cannot allocate the register map");
  }
}

RtuSlave::~RtuSlave() {
  disconnect_device();
  modbus_mapping_free(map_);
  modbus_free(ctx_);  // does not close an attached descriptor: that is the owner's
}

void RtuSlave::attach(int fd) noexcept {
  fd_ = fd;
  modbus_set_socket(ctx_, fd);
}

bool RtuSlave::connect_device(std::string& error) {
  if (modbus_connect(ctx_) == -1) {
    error = "cannot open " + options_.device + ": " + modbus_strerror(errno);
    return false;
  }
  fd_ = modbus_get_socket(ctx_);
  if (fd_ >= FD_SETSIZE) {
    disconnect_device();
    error = "descriptor beyond FD_SETSIZE";
    return false;
  }
  return true;
}

void RtuSlave::disconnect_device() noexcept {
  if (!options_.device.empty() && fd_ >= 0) modbus_close(ctx_);
  if (!options_.device.empty()) fd_ = -1;
}

double RtuSlave::model_time_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool RtuSlave::silenced_at(double t_s) const noexcept {
  for (const SilenceWindow& w : options_.faults.silences)
    if (t_s >= w.start_s && t_s < w.start_s + w.duration_s) return true;
  return false;
}

bool RtuSlave::serve_once(int wait_ms) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, wait_ms);
  if (ready < 0) return errno == EINTR;
  if (ready == 0) return true;
  if (p.revents & (POLLERR | POLLNVAL)) return false;
  if (!(p.revents & POLLIN)) {  // hung up with nothing to read: no client yet
    ::usleep(10000);
    return true;
  }
  std::array<std::uint8_t, MODBUS_RTU_MAX_ADU_LENGTH> req{};
  const int len = modbus_receive(ctx_, req.data());
  if (len < 0) {
    const int err = errno;
    if (err == EIO || err == ECONNRESET || err == EBADF || err == ENXIO) return false;
    // A bad CRC, a truncated request or line noise is no reason to quit.
    ++counters_.bad_requests;
    modbus_flush(ctx_);
    return true;
  }
  if (len == 0) {  // addressed to another slave
    ++counters_.not_for_us;
    return true;
  }
  ++counters_.requests;
  const double t_s = model_time_s();  // the sample is of the moment the request arrived
  if (silenced_at(t_s)) {
    ++counters_.silenced;
    return true;
  }
  const RtuFaults& f = options_.faults;
  if (f.exception_every > 0 && counters_.requests % static_cast<std::uint64_t>(f.exception_every) == 0) {
    ++counters_.exceptions_sent;
    modbus_reply_exception(ctx_, req.data(), static_cast<unsigned>(f.exception_code));
    return true;
  }
  const int function = req[1];
  if (function == MODBUS_FC_READ_INPUT_REGISTERS || function == MODBUS_FC_READ_HOLDING_REGISTERS)
    serve_read(req.data(), len, t_s);
  else
    modbus_reply(ctx_, req.data(), len, map_);  // libmodbus answers the rest (or refuses it)
  return true;
}

void RtuSlave::serve_read(const std::uint8_t* req, int req_len, double t_s) {
  const int first = (req[2] << 8) | req[3];
  const int count = (req[4] << 8) | req[5];
  const int base = options_.register_address;
  if (count < 1 || first < base || first + count > base + rtu::kMapRegisters) {
    modbus_reply(ctx_, req, req_len, map_);  // libmodbus sends the illegal-address exception
    return;
  }
  // Every read is one new sample: the counter moves on per sample served.
  const SimSample s = model_.sample(t_s);
  const rtu::ToolRegisters values{s.g, s.h, sample_counter_, s.saturated ? rtu::kStatusSaturated : std::uint16_t{0},
                                  drivers::temperature_to_wire(s.temperature_c)};
  const auto regs = rtu::encode_registers(values);
  std::memcpy(map_->tab_input_registers, regs.data(), sizeof regs);
  std::memcpy(map_->tab_registers, regs.data(), sizeof regs);
  ++counters_.data_replies;

  const RtuFaults& f = options_.faults;
  const std::uint64_t n = counters_.data_replies;
  const char* how = "ok";
  if (f.corrupt_crc_every > 0 && n % static_cast<std::uint64_t>(f.corrupt_crc_every) == 0) {
    how = "crc-corrupted";
    write_corrupted_reply(req, first - base, count);
  } else {
    if (f.noise_every > 0 && n % static_cast<std::uint64_t>(f.noise_every) == 0) {
      how = "after-noise";
      write_noise();
    }
    modbus_reply(ctx_, req, req_len, map_);
  }
  if (truth_log_ != nullptr) truth_log_->write(t_s, values.counter, values.status, s, how);
  ++sample_counter_;
}

// A reply that is right in every byte but the CRC, built by hand because
// libmodbus always sends a correct one.
void RtuSlave::write_corrupted_reply(const std::uint8_t* req, int first, int count) {
  std::vector<std::uint8_t> rsp{req[0], req[1], static_cast<std::uint8_t>(2 * count)};
  for (int i = first; i < first + count; ++i) {
    const std::uint16_t v =
        req[1] == MODBUS_FC_READ_INPUT_REGISTERS ? map_->tab_input_registers[i] : map_->tab_registers[i];
    rsp.push_back(static_cast<std::uint8_t>(v >> 8));
    rsp.push_back(static_cast<std::uint8_t>(v & 0xFF));
  }
  const std::uint16_t crc = static_cast<std::uint16_t>(mwd::crc16(rsp) ^ 0x0101u);  // both bytes wrong
  rsp.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  rsp.push_back(static_cast<std::uint8_t>(crc >> 8));
  if (::write(fd_, rsp.data(), rsp.size()) < 0) {
    // The port went away; the next serve_once() sees it.
  }
  ++counters_.crc_corrupted;
}

void RtuSlave::write_noise() {
  std::vector<std::uint8_t> noise(static_cast<std::size_t>(options_.faults.noise_bytes));
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::uint8_t& b : noise) b = static_cast<std::uint8_t>(byte(noise_rng_));
  if (::write(fd_, noise.data(), noise.size()) < 0) {
  }
  ++counters_.noise_bursts;
}

}  // namespace mwd::sim
