// The register map as a Modbus-RTU slave on a serial port (RS-485 PLCs).
// libmodbus opens and configures the port (baud, parity, data and stop bits);
// the frames are read from its fd on the epoll loop through RtuFramer and
// answered here, because modbus_receive() would block the loop in select()
// until a whole frame (or its byte timeout) arrived. A bad CRC is counted and
// resynchronised at once (RtuFramer), never fatal; other slaves' replies are
// stepped over, never answered.
#pragma once

#include <cstdint>
#include <string>

#include "daemon/base/event_loop.hpp"
#include "daemon/plc/image_source.hpp"
#include "daemon/plc/plc_config.hpp"
#include "daemon/plc/plc_counters.hpp"
#include "daemon/plc/rtu_framer.hpp"

struct _modbus;

namespace mwd::daemon::plc {

// Silence that ends a frame: 3.5 characters, but at least 5 ms because the
// loop sees bytes only as the kernel and USB adapters deliver them.
std::int64_t rtu_silence_ns(const PlcRtuConfig& config) noexcept;

class PlcRtuSlave {
 public:
  PlcRtuSlave(EventLoop& loop, const PlcRtuConfig& config, const ImageSource& image, PlcCounters& counters);
  ~PlcRtuSlave();
  PlcRtuSlave(const PlcRtuSlave&) = delete;
  PlcRtuSlave& operator=(const PlcRtuSlave&) = delete;

  void open();  // throws std::runtime_error naming the device and reason
  void close() noexcept;

 private:
  void on_readable(std::uint32_t events) noexcept;
  void on_silence() noexcept;  // the one-shot timer: the line is quiet since the last byte
  void answer(std::span<const std::uint8_t> adu) noexcept;
  void write_some() noexcept;
  static std::int64_t now_ns() noexcept;

  EventLoop& loop_;
  PlcRtuConfig config_;
  const ImageSource& image_;
  PlcCounters& counters_;
  _modbus* ctx_ = nullptr;
  int fd_ = -1;
  RtuFramer framer_;
  std::string out_;
  std::size_t out_off_ = 0;
  bool want_write_ = false;
  bool paused_ = false;  // the port hung up; retried every second
  int resume_timer_fd_ = -1;
  int silence_timer_fd_ = -1;  // one-shot, armed after bytes that left a partial frame
  std::int64_t silence_ns_;
};

}  // namespace mwd::daemon::plc
