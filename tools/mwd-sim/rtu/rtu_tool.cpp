// mwd-sim rtu: the simulated tool as a Modbus-RTU slave on a pty it creates
// (--pty LINK) or on a serial device (--device DEV). See docs/wire-modbus-rtu.md.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "tools/mwd-sim/rtu/pty_port.hpp"
#include "tools/mwd-sim/rtu/rtu_sim_options.hpp"
#include "tools/mwd-sim/rtu/rtu_slave.hpp"
#include "tools/mwd-sim/rtu/truth_log.hpp"
#include "tools/mwd-sim/sim_options.hpp"
#include "tools/mwd-sim/stand_pose.hpp"

namespace mwd::sim {

namespace {

using Clock = std::chrono::steady_clock;

// The serving port, pty or device, behind one open/close.
class ServingPort {
 public:
  ServingPort(const RtuSimOptions& o, RtuSlave& slave) : options_(o), slave_(slave) {
    if (!o.pty_link.empty()) pty_ = std::make_unique<PtyPort>(o.pty_link);
  }
  ~ServingPort() { close(); }

  bool open() {
    if (pty_) {
      pty_->open();
      slave_.attach(pty_->master_fd());
      std::printf("mwd-sim rtu: slave %d on %s (link %s)\n", options_.slave_id, pty_->slave_path().c_str(),
                  pty_->link_path().c_str());
    } else {
      std::string error;
      if (!slave_.connect_device(error)) {
        std::fprintf(stderr, "mwd-sim rtu: %s\n", error.c_str());
        return false;
      }
      std::printf("mwd-sim rtu: slave %d on %s\n", options_.slave_id, options_.device.c_str());
    }
    std::fflush(stdout);
    return true;
  }

  void close() noexcept {
    if (pty_) {
      slave_.attach(-1);
      pty_->close();
    } else {
      slave_.disconnect_device();
    }
  }

 private:
  const RtuSimOptions& options_;
  RtuSlave& slave_;
  std::unique_ptr<PtyPort> pty_;
};

// Sleeps in short steps so that SIGTERM is honoured promptly.
void pause_for(double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (!g_stop && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

}  // namespace

int run_rtu_tool(const SimOptions& options, const std::vector<std::string>& link_args) {
  for (const std::string& a : link_args)
    if (a == "--help" || a == "-h") {
      std::fputs(kRtuSimUsage, stdout);
      return 0;
    }
  const RtuSimOptions o = parse_rtu_sim_options(link_args);
  ToolModel model(options.model);
  std::unique_ptr<TruthLog> truth;
  if (!options.truth_log.empty()) truth = std::make_unique<TruthLog>(options.truth_log);
  const Clock::time_point start = Clock::now();
  RtuSlave slave(o, model, truth.get(), start);
  ServingPort port(o, slave);

  std::vector<double> reopens = o.faults.reopen_at_s;
  std::sort(reopens.begin(), reopens.end());
  std::size_t next_reopen = 0;

  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  bool up = port.open();
  if (!up && !o.pty_link.empty()) return 1;
  double last_flush = 0.0;
  std::optional<StandPose> stand;
  if (!options.stand_file.empty()) stand.emplace(options.stand_file);
  while (!g_stop) {
    const double t = elapsed();
    if (options.duration_s > 0.0 && t >= options.duration_s) break;
    if (stand) stand->update(model);
    if (next_reopen < reopens.size() && t >= reopens[next_reopen]) {
      ++next_reopen;
      port.close();
      std::printf("mwd-sim rtu: port closed at %.3f s\n", t);
      std::fflush(stdout);
      pause_for(o.faults.reopen_gap_s);
      up = port.open();
      continue;
    }
    if (!up || !slave.serve_once(20)) {
      // The device failed or is missing (an adapter pulled): try again shortly.
      port.close();
      pause_for(0.2);
      up = port.open();
    }
    if (truth && t - last_flush > 0.5) {
      truth->flush();
      last_flush = t;
    }
  }
  port.close();
  const SlaveCounters& c = slave.counters();
  std::printf(
      "mwd-sim rtu: stats requests=%llu data_replies=%llu exceptions_sent=%llu crc_corrupted=%llu "
      "noise_bursts=%llu silenced=%llu bad_requests=%llu not_for_us=%llu\n",
      static_cast<unsigned long long>(c.requests), static_cast<unsigned long long>(c.data_replies),
      static_cast<unsigned long long>(c.exceptions_sent), static_cast<unsigned long long>(c.crc_corrupted),
      static_cast<unsigned long long>(c.noise_bursts), static_cast<unsigned long long>(c.silenced),
      static_cast<unsigned long long>(c.bad_requests), static_cast<unsigned long long>(c.not_for_us));
  std::fflush(stdout);
  return 0;
}

}  // namespace mwd::sim
