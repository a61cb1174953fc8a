// The simulated tool's Modbus-RTU slave: answers FC03/FC04 reads of the
// register map with a fresh ToolModel sample each, through libmodbus, and
// injects the faults asked for (bad CRC, line noise, exception replies,
// silence). The port itself (pty or serial device) belongs to the caller.
#pragma once

#include <chrono>
#include <cstdint>
#include <random>
#include <string>

#include <modbus/modbus.h>

#include "sim/tool_model.hpp"
#include "tools/mwd-sim/rtu/rtu_sim_options.hpp"
#include "tools/mwd-sim/rtu/truth_log.hpp"

namespace mwd::sim {

struct SlaveCounters {
  std::uint64_t requests = 0;         // well-formed requests addressed to us
  std::uint64_t data_replies = 0;     // samples served (including corrupted ones)
  std::uint64_t exceptions_sent = 0;  // injected exception replies
  std::uint64_t crc_corrupted = 0;    // replies sent with a wrong CRC
  std::uint64_t noise_bursts = 0;     // bursts of random bytes before a reply
  std::uint64_t silenced = 0;         // requests left unanswered on purpose
  std::uint64_t bad_requests = 0;     // CRC errors, truncated requests
  std::uint64_t not_for_us = 0;       // requests to another slave id
};

class RtuSlave {
 public:
  // Model time is seconds since `start`, read when each request has arrived.
  RtuSlave(const RtuSimOptions& options, ToolModel& model, TruthLog* truth_log,
           std::chrono::steady_clock::time_point start);
  ~RtuSlave();
  RtuSlave(const RtuSlave&) = delete;
  RtuSlave& operator=(const RtuSlave&) = delete;

  // Serve on a descriptor someone else owns (a pty master).
  void attach(int fd) noexcept;
  // Device mode: open and configure options.device through libmodbus.
  bool connect_device(std::string& error);
  void disconnect_device() noexcept;

  // Waits up to wait_ms for one request and answers it. Returns false when
  // the port itself failed (the caller reopens it).
  bool serve_once(int wait_ms);

  const SlaveCounters& counters() const noexcept { return counters_; }

 private:
  double model_time_s() const noexcept;
  bool silenced_at(double t_s) const noexcept;
  void serve_read(const std::uint8_t* req, int req_len, double t_s);
  void write_corrupted_reply(const std::uint8_t* req, int first, int count);
  void write_noise();

  const RtuSimOptions& options_;
  const std::chrono::steady_clock::time_point start_;
  ToolModel& model_;
  TruthLog* truth_log_;
  modbus_t* ctx_ = nullptr;
  modbus_mapping_t* map_ = nullptr;
  int fd_ = -1;
  std::uint16_t sample_counter_ = 0;
  std::mt19937 noise_rng_;
  SlaveCounters counters_;
};

}  // namespace mwd::sim
